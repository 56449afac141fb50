//! UDP sockets for the league's streams: multicast receivers (vision, referee, tracker),
//! multicast senders (replay, the embedded simulator) and a unicast sender (grSim commands).
//!
//! Receivers set SO_REUSEADDR and SO_REUSEPORT so that several programs (our AI, a viewer,
//! a recorder, the game controller's own tools) can all listen to the same group and port at
//! once, which is how every SSL setup runs. On one machine the group must be routed to the
//! loopback device (`ip route replace 224.0.0.0/4 dev lo`) and receivers join on 127.0.0.1.

use std::io;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4};

use serde::{Deserialize, Serialize};
use socket2::{Domain, Protocol, SockAddr, Socket, Type};
use tokio::net::UdpSocket;

/// One multicast stream: the group and port it is sent to and the local interface (by its
/// IPv4 address) to join it on. `0.0.0.0` lets the kernel pick the interface from its routes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Endpoint {
    /// Multicast group, e.g. 224.5.23.2 for vision.
    pub group: Ipv4Addr,
    /// UDP port, e.g. 10006 (SSL-Vision) or 10020 (grSim).
    pub port: u16,
    /// Address of the local interface to join on and send from.
    pub interface: Ipv4Addr,
}

impl Endpoint {
    /// SSL-Vision on a real field: 224.5.23.2:10006.
    pub const VISION: Self = Self::new(Ipv4Addr::new(224, 5, 23, 2), 10006);
    /// grSim's vision stream: 224.5.23.2:10020.
    pub const GRSIM_VISION: Self = Self::new(Ipv4Addr::new(224, 5, 23, 2), 10020);
    /// The game controller's referee messages: 224.5.23.1:10003.
    pub const REFEREE: Self = Self::new(Ipv4Addr::new(224, 5, 23, 1), 10003);
    /// An external tracker's output: 224.5.23.2:10010.
    pub const TRACKER: Self = Self::new(Ipv4Addr::new(224, 5, 23, 2), 10010);

    /// `group:port` on the default interface (0.0.0.0).
    pub const fn new(group: Ipv4Addr, port: u16) -> Self {
        Self {
            group,
            port,
            interface: Ipv4Addr::UNSPECIFIED,
        }
    }

    /// The same stream on another interface.
    pub const fn on(self, interface: Ipv4Addr) -> Self {
        Self { interface, ..self }
    }

    /// Where senders address their datagrams.
    pub fn target(&self) -> SocketAddrV4 {
        SocketAddrV4::new(self.group, self.port)
    }
}

impl std::fmt::Display for Endpoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{} on {}", self.group, self.port, self.interface)
    }
}

fn context(e: io::Error, what: &str, ep: &Endpoint) -> io::Error {
    io::Error::new(e.kind(), format!("{what} for {ep}: {e}"))
}

/// A non-blocking std socket that has joined `ep.group` on `ep.interface`. Split from
/// [`receiver`] so code without a tokio runtime (tests, tools) can use it too.
pub fn receiver_std(ep: &Endpoint) -> io::Result<std::net::UdpSocket> {
    if !ep.group.is_multicast() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{} is not a multicast group (224.0.0.0/4)", ep.group),
        ));
    }
    let socket = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP))
        .map_err(|e| context(e, "creating a UDP socket", ep))?;
    socket
        .set_reuse_address(true)
        .map_err(|e| context(e, "setting SO_REUSEADDR", ep))?;
    #[cfg(all(unix, not(any(target_os = "solaris", target_os = "illumos"))))]
    socket
        .set_reuse_port(true)
        .map_err(|e| context(e, "setting SO_REUSEPORT", ep))?;
    // Vision at 60 Hz × 4 cameras comes in bursts; a larger buffer rides out a slow tick.
    // Failure is harmless (the kernel caps it), so it is not an error.
    let _ = socket.set_recv_buffer_size(1 << 20);
    // On Unix, binding to the group address (not 0.0.0.0) keeps datagrams of other groups that
    // share the port out of this socket; Windows cannot bind to a multicast address.
    let bind_ip = if cfg!(windows) {
        Ipv4Addr::UNSPECIFIED
    } else {
        ep.group
    };
    socket
        .bind(&SockAddr::from(SocketAddrV4::new(bind_ip, ep.port)))
        .map_err(|e| context(e, "binding", ep))?;
    socket
        .join_multicast_v4(&ep.group, &ep.interface)
        .map_err(|e| context(e, "joining the group", ep))?;
    // Lets a sender in the same program or on the same host (replay, embedded simulator) be heard.
    socket
        .set_multicast_loop_v4(true)
        .map_err(|e| context(e, "setting IP_MULTICAST_LOOP", ep))?;
    socket
        .set_nonblocking(true)
        .map_err(|e| context(e, "setting non-blocking mode", ep))?;
    Ok(socket.into())
}

/// A tokio socket that receives the stream `ep`. Must be called inside a tokio runtime.
pub fn receiver(ep: &Endpoint) -> io::Result<UdpSocket> {
    UdpSocket::from_std(receiver_std(ep)?)
}

/// A non-blocking std socket that sends to `ep` (connected to the group, so plain `send`
/// works), from `ep.interface`, with the given TTL and loopback on.
pub fn sender_std(ep: &Endpoint, ttl: u32) -> io::Result<std::net::UdpSocket> {
    let socket = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP))
        .map_err(|e| context(e, "creating a UDP socket", ep))?;
    if !ep.interface.is_unspecified() {
        socket
            .set_multicast_if_v4(&ep.interface)
            .map_err(|e| context(e, "setting IP_MULTICAST_IF", ep))?;
    }
    socket
        .set_multicast_ttl_v4(ttl)
        .map_err(|e| context(e, "setting IP_MULTICAST_TTL", ep))?;
    socket
        .set_multicast_loop_v4(true)
        .map_err(|e| context(e, "setting IP_MULTICAST_LOOP", ep))?;
    socket
        .bind(&SockAddr::from(SocketAddrV4::new(ep.interface, 0)))
        .map_err(|e| context(e, "binding", ep))?;
    socket
        .connect(&SockAddr::from(ep.target()))
        .map_err(|e| context(e, "connecting", ep))?;
    socket
        .set_nonblocking(true)
        .map_err(|e| context(e, "setting non-blocking mode", ep))?;
    Ok(socket.into())
}

/// A tokio socket connected to the group of `ep`; `send(bytes)` multicasts. TTL 1 keeps a
/// replay on the local network. Must be called inside a tokio runtime.
pub fn sender(ep: &Endpoint, ttl: u32) -> io::Result<UdpSocket> {
    UdpSocket::from_std(sender_std(ep, ttl)?)
}

/// A tokio socket connected to a unicast target (grSim's command port 20011, the simulation
/// protocol's 10300..10302). Replies (`Robots_Status`, `RobotControlResponse`) come back to
/// this socket's port, so keep it to read them. Because the socket is connected, an ICMP
/// "port unreachable" (simulator not running yet) surfaces as `ConnectionRefused` on a later
/// `send`/`recv`: treat that as transient. Must be called inside a tokio runtime.
pub async fn unicast_sender(target: SocketAddr) -> io::Result<UdpSocket> {
    // A simulator on this machine is answered from loopback only: the reply port is not
    // reachable from the network.
    let local: SocketAddr = match target {
        SocketAddr::V4(t) if t.ip().is_loopback() => SocketAddr::from((Ipv4Addr::LOCALHOST, 0)),
        SocketAddr::V6(t) if t.ip().is_loopback() => {
            SocketAddr::from((std::net::Ipv6Addr::LOCALHOST, 0))
        }
        SocketAddr::V4(_) => SocketAddr::from((Ipv4Addr::UNSPECIFIED, 0)),
        SocketAddr::V6(_) => SocketAddr::from((std::net::Ipv6Addr::UNSPECIFIED, 0)),
    };
    let socket = UdpSocket::bind(local).await?;
    socket
        .connect(target)
        .await
        .map_err(|e| io::Error::new(e.kind(), format!("connecting to {target}: {e}")))?;
    Ok(socket)
}
