//! What the tools that drive a simulator from outside share (`tikitaka referee`,
//! `tikitaka probe`): its vision, tracked in the vision frame, and a socket to its legacy
//! command port (replacement and robot commands).

use crate::config::{Config, TeamColor};
use crate::io::decode::{Counters, decode_vision};
use crate::io::multicast::{Endpoint, receiver_std};
use crate::proto::SslDetectionFrame;
use crate::world::tracker::Tracker;
use crate::world::{Frame, World};
use anyhow::Context;
use std::net::{SocketAddr, UdpSocket};
use std::time::Instant;

/// A socket for grSim's legacy packets and where they go (`network.simulator_host:
/// grsim_command_port`): bound on loopback for a simulator on this machine, else on
/// `network.interface`.
pub fn grsim_command_socket(config: &Config) -> anyhow::Result<(UdpSocket, SocketAddr)> {
    let n = &config.network;
    let target = format!("{}:{}", n.simulator_host, n.grsim_command_port);
    let sim: SocketAddr = std::net::ToSocketAddrs::to_socket_addrs(&target)
        .with_context(|| format!("network.simulator_host {target}"))?
        .find(SocketAddr::is_ipv4)
        .with_context(|| format!("network.simulator_host {target} has no IPv4 address"))?;
    let bind = if sim.ip().is_loopback() {
        std::net::Ipv4Addr::LOCALHOST
    } else {
        n.interface
    };
    let socket = UdpSocket::bind((bind, 0)).context("command socket")?;
    Ok((socket, sim))
}

/// The simulator's vision (`network.vision_*`, non-blocking) fed into our tracker.
pub struct VisionIn {
    socket: UdpSocket,
    pub endpoint: Endpoint,
    tracker: Tracker,
    frame: Frame,
    pub counters: Counters,
    /// Detection frames received.
    pub frames: u64,
    /// When the last detection frame came.
    pub last_frame: Option<Instant>,
    buf: Vec<u8>,
}

impl VisionIn {
    pub fn open(config: &Config) -> anyhow::Result<Self> {
        let n = &config.network;
        let endpoint = Endpoint::new(n.vision_group, n.vision_port).on(n.interface);
        let socket =
            receiver_std(&endpoint).with_context(|| format!("vision receiver {endpoint}"))?;
        socket.set_nonblocking(true)?;
        Ok(Self {
            socket,
            endpoint,
            tracker: Tracker::new(config),
            frame: Frame::new(TeamColor::Blue, false),
            counters: Counters::default(),
            frames: 0,
            last_frame: None,
            buf: vec![0u8; 65536],
        })
    }

    /// Reads everything vision has sent into the tracker, showing each detection frame to
    /// `on_detection` too; true when a new detection frame came.
    pub fn pump(
        &mut self,
        mut on_detection: impl FnMut(&SslDetectionFrame),
    ) -> anyhow::Result<bool> {
        let mut fresh = false;
        loop {
            match self.socket.recv(&mut self.buf) {
                Ok(len) => {
                    if let Some(p) = self.counters.record(decode_vision(&self.buf[..len])) {
                        let now = crate::live::unix_now();
                        if let Some(g) = &p.geometry {
                            self.tracker.push_geometry(g);
                        }
                        if let Some(d) = &p.detection {
                            on_detection(d);
                            self.tracker.push_detection(d, now);
                            self.frames += 1;
                            self.last_frame = Some(Instant::now());
                            fresh = true;
                        }
                    }
                }
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => return Ok(fresh),
                Err(e) => return Err(e).context("vision socket"),
            }
        }
    }

    /// The tracked world now, in the vision frame (blue as "ours", no side flip).
    pub fn world(&self) -> World {
        self.tracker.world(crate::live::unix_now(), &self.frame)
    }
}
