//! The embedded simulator and automatic game controller: whole matches headless (in-process,
//! as fast as the CPU allows) or as a grSim-compatible network server.

pub mod ball;
pub mod baseline;
pub mod match_runner;
pub mod opponents;
pub mod referee;
pub mod server;
pub mod shapes;
pub mod team;
pub mod vision;
pub mod world;
