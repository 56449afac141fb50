//! The radio of the live loop: our `Commands` out to grSim, a simulation-protocol simulator or
//! the serial bridge, with whatever the backend sends back counted.

use crate::command::Commands;
use crate::config::{Config, RadioBackend, TeamColor};
use crate::io::decode::{Counters, decode_robot_control_response, decode_robots_status};
use crate::io::multicast::unicast_sender;
use crate::io::radio::grsim::GrSimEncoder;
use crate::io::radio::serial::SerialEncoder;
use crate::io::radio::simproto::{SimProtoEncoder, keep_alive};
use anyhow::Context as _;
use std::net::{SocketAddr, ToSocketAddrs};
use tokio::net::UdpSocket;

/// One open radio.
pub enum Radio {
    GrSim {
        socket: UdpSocket,
        encoder: GrSimEncoder,
        status: Counters,
    },
    Simulation {
        ours: UdpSocket,
        other: UdpSocket,
        encoder: SimProtoEncoder,
        feedback: Counters,
    },
    Serial {
        port: Box<dyn serialport::SerialPort>,
        encoder: SerialEncoder,
    },
    None,
}

fn resolve(host: &str, port: u16) -> anyhow::Result<SocketAddr> {
    (host, port)
        .to_socket_addrs()
        .with_context(|| format!("resolving simulator host {host}:{port}"))?
        .find(SocketAddr::is_ipv4)
        .with_context(|| format!("no IPv4 address for {host}"))
}

impl Radio {
    /// Opens the backend named in `[radio]`. Must be called inside a tokio runtime.
    pub async fn open(config: &Config, color: TeamColor) -> anyhow::Result<Self> {
        let n = &config.network;
        let chip = config.ball.chip.angle_deg;
        let rearm = config.radio.kick_rearm;
        Ok(match config.radio.backend {
            RadioBackend::Grsim => Radio::GrSim {
                socket: unicast_sender(resolve(&n.simulator_host, n.grsim_command_port)?).await?,
                encoder: GrSimEncoder::new(color, chip, rearm),
                status: Counters::default(),
            },
            RadioBackend::Simulation => {
                let (ours, other) = match color {
                    TeamColor::Blue => (n.simulation_blue_port, n.simulation_yellow_port),
                    TeamColor::Yellow => (n.simulation_yellow_port, n.simulation_blue_port),
                };
                Radio::Simulation {
                    ours: unicast_sender(resolve(&n.simulator_host, ours)?).await?,
                    other: unicast_sender(resolve(&n.simulator_host, other)?).await?,
                    encoder: SimProtoEncoder::new(chip, 1000.0, rearm),
                    feedback: Counters::default(),
                }
            }
            RadioBackend::Serial => {
                let port = serialport::new(&config.radio.serial_device, config.radio.serial_baud)
                    .timeout(std::time::Duration::from_millis(5))
                    .open()
                    .with_context(|| {
                        format!("opening serial radio {}", config.radio.serial_device)
                    })?;
                Radio::Serial {
                    port,
                    encoder: SerialEncoder::new(rearm),
                }
            }
            RadioBackend::None => Radio::None,
        })
    }

    /// Sends one frame of commands. Transient send errors (simulator not up yet) are logged
    /// at debug level and do not stop the loop.
    pub async fn send(
        &mut self,
        commands: &Commands,
        now: f64,
        orientation: impl Fn(u32) -> Option<f32>,
    ) {
        let result = match self {
            Radio::GrSim {
                socket, encoder, ..
            } => socket
                .send(&encoder.encode(commands, now, orientation))
                .await
                .map(|_| ()),
            Radio::Simulation {
                ours,
                other,
                encoder,
                ..
            } => {
                let a = ours.send(&encoder.encode(commands, now, orientation)).await;
                let b = other.send(&keep_alive()).await;
                a.and(b).map(|_| ())
            }
            Radio::Serial { port, encoder } => {
                use std::io::Write;
                port.write_all(&encoder.encode(commands, now, orientation))
            }
            Radio::None => Ok(()),
        };
        if let Err(e) = result {
            tracing::debug!("radio send failed: {e}");
        }
    }

    /// Reads back whatever the backend answered (robot status, feedback), without waiting.
    pub fn poll_replies(&mut self) {
        let mut buf = [0u8; 2048];
        match self {
            Radio::GrSim { socket, status, .. } => {
                while let Ok(n) = socket.try_recv(&mut buf) {
                    status.record(decode_robots_status(&buf[..n]));
                }
            }
            Radio::Simulation { ours, feedback, .. } => {
                while let Ok(n) = ours.try_recv(&mut buf) {
                    if let Some(r) = feedback.record(decode_robot_control_response(&buf[..n])) {
                        for e in r.errors {
                            tracing::warn!("simulator error {:?}: {:?}", e.code, e.message);
                        }
                    }
                }
            }
            _ => {}
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Radio::GrSim { .. } => "grsim",
            Radio::Simulation { .. } => "simulation",
            Radio::Serial { .. } => "serial",
            Radio::None => "none",
        }
    }
}
