//! The embedded simulator and automatic game controller: whole matches headless (in-process,
//! as fast as the CPU allows) or as a grSim-compatible network server.

pub mod ball;
pub mod shapes;
pub mod world;
