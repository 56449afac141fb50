//! tikitaka: a RoboCup Small Size League team AI.
//!
//! The core (physics, world, pass, score, ai, sim) is sans-IO; `io` is the only module that
//! touches bytes and sockets. See README.md and `../shared/design.md`.

pub mod cli;
pub mod physics;
pub mod proto;
pub mod viz;
