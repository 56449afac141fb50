//! tikitaka: a RoboCup Small Size League team AI.
//!
//! The core (physics, world, pass, score, ai, sim) is sans-IO; `io` is the only module that
//! touches bytes and sockets. See README.md and docs/.

pub mod ai;
pub mod cli;
pub mod command;
pub mod config;
pub mod geometry;
pub mod io;
pub mod live;
pub mod pass;
pub mod physics;
pub mod proto;
pub mod score;
pub mod sim;
pub mod view;
pub mod viz;
pub mod world;
