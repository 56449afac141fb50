//! Typed decoders for every message the program receives or sends, and per-source counters.
//!
//! The network hands us bytes that anybody could have sent: every decoder returns a `Result`
//! and never panics (prost bounds recursion and checks lengths). A caller that keeps a
//! [`Counters`] per source counts and skips bad packets, so a broken sender shows up in the
//! statistics instead of stopping the program.

use prost::Message;
use serde::Serialize;

use crate::proto::{
    GrSimPacket, Referee, RobotControl, RobotControlResponse, RobotsStatus, SimulatorCommand,
    SimulatorResponse, SslWrapperPacket, TrackerWrapperPacket,
};

/// Largest datagram a decoder accepts. UDP over IPv4 cannot carry more than 65,507 bytes, so
/// anything bigger came from a corrupt file, not from the league's senders.
pub const MAX_DATAGRAM: usize = 65_535;

/// Why bytes could not be turned into a message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DecodeError {
    /// The bytes are not a valid protobuf encoding of the expected message.
    #[error("malformed {kind} ({len} bytes): {reason}")]
    Malformed {
        kind: &'static str,
        len: usize,
        reason: String,
    },
    /// Valid protobuf, but it carries nothing the message must have (e.g. a vision packet with
    /// neither detection nor geometry: what random bytes often decode to).
    #[error("empty {kind} ({len} bytes): {what}")]
    Empty {
        kind: &'static str,
        len: usize,
        what: &'static str,
    },
    /// Longer than any UDP datagram.
    #[error("{kind} of {len} bytes exceeds the {max}-byte datagram limit")]
    TooLarge {
        kind: &'static str,
        len: usize,
        max: usize,
    },
}

fn decode_as<M: Message + Default>(kind: &'static str, bytes: &[u8]) -> Result<M, DecodeError> {
    if bytes.len() > MAX_DATAGRAM {
        return Err(DecodeError::TooLarge {
            kind,
            len: bytes.len(),
            max: MAX_DATAGRAM,
        });
    }
    M::decode(bytes).map_err(|e| DecodeError::Malformed {
        kind,
        len: bytes.len(),
        reason: e.to_string(),
    })
}

/// Decodes an `SSL_WrapperPacket` (SSL-Vision, grSim, the embedded simulator).
///
/// A packet with neither `detection` nor `geometry` is rejected: no sender produces one, and
/// it is what stray or garbage bytes usually parse into.
pub fn decode_vision(bytes: &[u8]) -> Result<SslWrapperPacket, DecodeError> {
    let p: SslWrapperPacket = decode_as("SSL_WrapperPacket", bytes)?;
    if p.detection.is_none() && p.geometry.is_none() {
        return Err(DecodeError::Empty {
            kind: "SSL_WrapperPacket",
            len: bytes.len(),
            what: "neither detection nor geometry",
        });
    }
    Ok(p)
}

/// Decodes a game-controller `Referee` message. A zero-length datagram is rejected: the
/// message has required fields, so a real one is never empty.
pub fn decode_referee(bytes: &[u8]) -> Result<Referee, DecodeError> {
    if bytes.is_empty() {
        return Err(DecodeError::Empty {
            kind: "Referee",
            len: 0,
            what: "zero-length datagram",
        });
    }
    decode_as("Referee", bytes)
}

/// Decodes a `TrackerWrapperPacket` (an external tracker's output).
pub fn decode_tracker(bytes: &[u8]) -> Result<TrackerWrapperPacket, DecodeError> {
    if bytes.is_empty() {
        return Err(DecodeError::Empty {
            kind: "TrackerWrapperPacket",
            len: 0,
            what: "zero-length datagram",
        });
    }
    decode_as("TrackerWrapperPacket", bytes)
}

/// Decodes a legacy grSim command packet (`grSim_Packet`, UDP 20011); the embedded simulator
/// receives these.
pub fn decode_grsim_packet(bytes: &[u8]) -> Result<GrSimPacket, DecodeError> {
    decode_as("grSim_Packet", bytes)
}

/// Decodes grSim's `Robots_Status` (infrared and kick feedback, UDP 30011/30012).
pub fn decode_robots_status(bytes: &[u8]) -> Result<RobotsStatus, DecodeError> {
    decode_as("Robots_Status", bytes)
}

/// Decodes a simulation-protocol `RobotControl`. An empty one is valid: it is the keep-alive.
pub fn decode_robot_control(bytes: &[u8]) -> Result<RobotControl, DecodeError> {
    decode_as("RobotControl", bytes)
}

/// Decodes a simulation-protocol `RobotControlResponse` (errors and per-robot feedback).
pub fn decode_robot_control_response(bytes: &[u8]) -> Result<RobotControlResponse, DecodeError> {
    decode_as("RobotControlResponse", bytes)
}

/// Decodes a simulation-protocol `SimulatorCommand` (teleport, speed, configuration).
pub fn decode_simulator_command(bytes: &[u8]) -> Result<SimulatorCommand, DecodeError> {
    decode_as("SimulatorCommand", bytes)
}

/// Decodes a simulation-protocol `SimulatorResponse`.
pub fn decode_simulator_response(bytes: &[u8]) -> Result<SimulatorResponse, DecodeError> {
    decode_as("SimulatorResponse", bytes)
}

/// Good and bad packet counts of one source, and the last error, for the live loop and the
/// tools to print. A malformed packet is counted here and skipped, never fatal.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Counters {
    /// Packets that decoded.
    pub good: u64,
    /// Packets that did not.
    pub bad: u64,
    /// The most recent decode error, as text.
    pub last_error: Option<String>,
}

impl Counters {
    /// Counts `result` and hands back the message if there is one, so a receive loop reads
    /// `if let Some(p) = counters.record(decode_vision(buf)) { ... }`.
    pub fn record<T>(&mut self, result: Result<T, DecodeError>) -> Option<T> {
        match result {
            Ok(v) => {
                self.good += 1;
                Some(v)
            }
            Err(e) => {
                self.bad += 1;
                tracing::debug!(error = %e, "dropped a malformed packet");
                self.last_error = Some(e.to_string());
                None
            }
        }
    }

    /// Decodes `bytes` with `decoder` and counts the outcome.
    pub fn decode<T>(
        &mut self,
        bytes: &[u8],
        decoder: impl FnOnce(&[u8]) -> Result<T, DecodeError>,
    ) -> Option<T> {
        self.record(decoder(bytes))
    }

    /// All packets seen.
    pub fn total(&self) -> u64 {
        self.good + self.bad
    }
}

impl std::fmt::Display for Counters {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} good, {} bad", self.good, self.bad)?;
        if let Some(e) = &self.last_error {
            write!(f, " (last error: {e})")?;
        }
        Ok(())
    }
}
