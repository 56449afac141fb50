//! Command-line front ends. Each handler is a plain `pub fn` (or `async fn`) that takes its
//! parsed arguments and explicit endpoints, so `main.rs` only parses and dispatches and tests
//! can call the handlers directly.

pub mod log;

use std::net::{Ipv4Addr, SocketAddrV4};

use crate::io::multicast::Endpoint;

/// Where the multicast streams are, until the configuration file provides them. Defaults are
/// the league's: SSL-Vision 224.5.23.2:10006 (grSim sends on 10020), referee 224.5.23.1:10003.
#[derive(Debug, Clone, clap::Args)]
pub struct EndpointArgs {
    /// Vision multicast group and port (grSim: 224.5.23.2:10020).
    #[arg(long, value_name = "ADDR:PORT", default_value = "224.5.23.2:10006")]
    pub vision: SocketAddrV4,
    /// Referee (game controller) multicast group and port.
    #[arg(long, value_name = "ADDR:PORT", default_value = "224.5.23.1:10003")]
    pub referee: SocketAddrV4,
    /// Local interface address to join the groups on and send from (127.0.0.1 for loopback).
    #[arg(long, value_name = "IP", default_value = "0.0.0.0")]
    pub interface: Ipv4Addr,
}

impl EndpointArgs {
    /// The vision stream.
    pub fn vision(&self) -> Endpoint {
        Endpoint::new(*self.vision.ip(), self.vision.port()).on(self.interface)
    }

    /// The referee stream.
    pub fn referee(&self) -> Endpoint {
        Endpoint::new(*self.referee.ip(), self.referee.port()).on(self.interface)
    }
}
