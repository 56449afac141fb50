//! Pictures: bitmap plots drawn with plotters (no system font libraries needed).

pub mod feasible;
pub mod heatmap;
