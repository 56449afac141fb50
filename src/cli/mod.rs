//! Command-line front ends. Each handler is a plain `pub fn` (or `async fn`) that takes its
//! parsed arguments and explicit endpoints, so `main.rs` only parses and dispatches and tests
//! can call the handlers directly.

pub mod log;
pub mod match_;
pub mod sim;

use std::net::{Ipv4Addr, SocketAddrV4};

use crate::config::NetworkConfig;
use crate::io::multicast::Endpoint;

/// Command-line overrides of the multicast streams; whatever is not given comes from the
/// `[network]` section of the configuration (league defaults: SSL-Vision 224.5.23.2:10006,
/// grSim 10020, referee 224.5.23.1:10003, interface 0.0.0.0).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct EndpointArgs {
    /// Vision multicast group and port [config: network.vision_group/vision_port].
    #[arg(long, value_name = "ADDR:PORT")]
    pub vision: Option<SocketAddrV4>,
    /// Referee multicast group and port [config: network.referee_group/referee_port].
    #[arg(long, value_name = "ADDR:PORT")]
    pub referee: Option<SocketAddrV4>,
    /// Local interface address to join on and send from, 127.0.0.1 for loopback
    /// [config: network.interface].
    #[arg(long, value_name = "IP")]
    pub interface: Option<Ipv4Addr>,
}

impl EndpointArgs {
    fn interface(&self, net: &NetworkConfig) -> Ipv4Addr {
        self.interface.unwrap_or(net.interface)
    }

    /// The vision stream: the flag if given, else the configuration.
    pub fn vision(&self, net: &NetworkConfig) -> Endpoint {
        let (group, port) = self
            .vision
            .map_or((net.vision_group, net.vision_port), |a| (*a.ip(), a.port()));
        Endpoint::new(group, port).on(self.interface(net))
    }

    /// The referee stream: the flag if given, else the configuration.
    pub fn referee(&self, net: &NetworkConfig) -> Endpoint {
        let (group, port) = self
            .referee
            .map_or((net.referee_group, net.referee_port), |a| {
                (*a.ip(), a.port())
            });
        Endpoint::new(group, port).on(self.interface(net))
    }
}
