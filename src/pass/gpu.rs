//! GPU sweep (placeholder while the pipeline is written).
use super::frame::{Frame, Outcome};
use super::grid::{Action, ActionGrid};
use crate::config::Config;

pub struct GpuSweep;

impl GpuSweep {
    pub fn new(_config: &Config, _grid: &ActionGrid) -> anyhow::Result<Self> {
        anyhow::bail!("not built yet")
    }
    pub fn outcomes(&mut self, _frame: &Frame, _actions: &[Action]) -> Vec<Outcome> {
        Vec::new()
    }
}
