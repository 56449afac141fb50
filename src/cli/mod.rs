//! Command-line front ends. Each handler is a plain `pub fn` (or `async fn`) that takes its
//! parsed arguments and explicit endpoints, so `main.rs` only parses and dispatches and tests
//! can call the handlers directly.

/// `--FLAG` must be a positive, finite number of seconds.
pub fn ensure_positive(flag: &str, seconds: f64) -> anyhow::Result<()> {
    anyhow::ensure!(
        seconds.is_finite() && seconds > 0.0,
        "--{flag} must be positive, is {seconds}"
    );
    Ok(())
}

pub mod eval;
pub mod flood;
pub mod heatmap;
pub mod ladder;
pub mod log;
pub mod match_;
pub mod model;
pub mod netmatch;
pub mod probe;
pub mod referee;
pub mod sim;
pub mod simlink;
pub mod soak;
pub mod sweep;
pub mod track;
pub mod train;

use std::net::{Ipv4Addr, SocketAddrV4};

use crate::config::NetworkConfig;
use crate::io::multicast::Endpoint;

/// Command-line overrides of the multicast streams; whatever is not given comes from the
/// `[network]` section of the configuration (league defaults: SSL-Vision 224.5.23.2:10006,
/// grSim 10020, referee 224.5.23.1:10003, interface 127.0.0.1: this machine only).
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

/// A comma-separated list of finite numbers ("X,Y" or "X,Y,VX,VY").
///
/// A newtype, not `Vec<f32>`: clap would read a `Vec` field as "many values" and panic on the
/// type mismatch with this parser.
#[derive(Clone, Debug, PartialEq)]
pub struct Floats(pub Vec<f32>);

/// Parses "X,Y" or "X,Y,VX,VY" (finite numbers, metres and m/s) for clap.
pub fn parse_floats(s: &str) -> Result<Floats, String> {
    s.split(',')
        .map(|t| {
            let v: f32 = t
                .trim()
                .parse()
                .map_err(|_| format!("{t:?} in {s:?} is not a number"))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!("{t:?} in {s:?} is not finite"))
            }
        })
        .collect::<Result<_, _>>()
        .map(Floats)
}

/// A finite, non-negative number for clap.
pub fn parse_non_negative(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("{s:?} is not a finite number >= 0")),
    }
}

/// A time step for clap: 0.1 ms to 1 s, so that a path has a sane number of samples.
pub fn parse_dt(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(v) if (1e-4..=1.0).contains(&v) => Ok(v),
        _ => Err(format!("{s:?} is not a time step in [0.0001, 1] s")),
    }
}
