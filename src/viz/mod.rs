//! Pictures: bitmap plots drawn with plotters (no system font libraries needed: text comes
//! from the bitmap font in [`text`]).

pub mod curve;
pub mod feasible;
pub mod field;
pub mod heatmap;
pub mod summary;
pub mod text;
