//! Pictures of the models: PNG heatmaps (plotters, bitmap backend only).

pub mod heatmap;
