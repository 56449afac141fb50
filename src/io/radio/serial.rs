//! Our serial radio bridge for real robots: a small framed binary format with a CRC.
//!
//! One frame carries every robot's command for one tick (all integers little-endian):
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 2 | magic `0x54 0x4B` ("TK") |
//! | 2 | 1 | format version, 1 |
//! | 3 | 1 | sequence number (wraps at 255) |
//! | 4 | 1 | n, robot entries that follow (0..=16) |
//! | 5 | 10·n | entries: `id u8`, `forward i16` mm/s, `left i16` mm/s, `angular i16` mrad/s, `kick u8` (0.1 m/s, 0 = none), `flags u8` (bit 0 chip, bit 1 dribbler on), `dribbler u8` (0–255 power) |
//! | 5+10·n | 2 | CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) over bytes 2..5+10·n |
//!
//! Velocities are in the robot's frame (forward, left), saturated to the i16 range.

use super::{KickLatch, to_local};
use crate::command::Commands;
use crate::config::KickMode;

pub const MAGIC: [u8; 2] = [0x54, 0x4B];
pub const VERSION: u8 = 1;
pub const MAX_ROBOTS: usize = 16;
const ENTRY: usize = 10;
const HEADER: usize = 5;
const CRC: crc::Crc<u16> = crc::Crc::<u16>::new(&crc::CRC_16_IBM_3740);

/// One robot's entry, decoded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SerialEntry {
    pub id: u8,
    pub forward_mm_s: i16,
    pub left_mm_s: i16,
    pub angular_mrad_s: i16,
    /// Kick speed in 0.1 m/s; 0 = no kick.
    pub kick: u8,
    pub chip: bool,
    pub dribbler_on: bool,
    pub dribbler: u8,
}

#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SerialFrameError {
    #[error("frame too short: {0} bytes")]
    TooShort(usize),
    #[error("bad magic {0:02x?}")]
    BadMagic([u8; 2]),
    #[error("unsupported version {0}")]
    Version(u8),
    #[error("{0} robot entries, at most {MAX_ROBOTS}")]
    TooMany(usize),
    #[error("length {got} does not match {want} for the entry count")]
    Length { got: usize, want: usize },
    #[error("CRC mismatch: frame says {got:#06x}, computed {want:#06x}")]
    Crc { got: u16, want: u16 },
}

/// Encodes frames for the bridge, with the kick latch and a sequence counter.
pub struct SerialEncoder {
    seq: u8,
    latch: KickLatch,
}

impl Default for SerialEncoder {
    fn default() -> Self {
        Self::new(super::KICK_REARM)
    }
}

fn sat_i16(v: f32) -> i16 {
    v.round().clamp(i16::MIN as f32, i16::MAX as f32) as i16
}

impl SerialEncoder {
    /// `kick_rearm`: see `KickLatch`.
    pub fn new(kick_rearm: f64) -> Self {
        Self {
            seq: 0,
            latch: KickLatch::new(kick_rearm),
        }
    }

    /// The frame for this tick; robots beyond 16 or with ids over 255 are left out.
    pub fn encode(
        &mut self,
        commands: &Commands,
        now: f64,
        orientation: impl Fn(u32) -> Option<f32>,
    ) -> Vec<u8> {
        let entries: Vec<SerialEntry> = commands
            .robots
            .iter()
            .filter(|c| c.id <= u8::MAX as u32)
            .take(MAX_ROBOTS)
            .map(|cmd| {
                let local = to_local(cmd, orientation(cmd.id).unwrap_or(0.0));
                let kick = self.latch.filter(cmd.id, cmd.kick, now);
                SerialEntry {
                    id: cmd.id as u8,
                    forward_mm_s: sat_i16(local.forward * 1000.0),
                    left_mm_s: sat_i16(local.left * 1000.0),
                    angular_mrad_s: sat_i16(local.angular * 1000.0),
                    kick: kick.map_or(0, |k| (k.speed * 10.0).round().clamp(0.0, 255.0) as u8),
                    chip: kick.is_some_and(|k| k.mode == KickMode::Chip),
                    dribbler_on: cmd.dribbler > 0.0,
                    dribbler: (cmd.dribbler.clamp(0.0, 1.0) * 255.0).round() as u8,
                }
            })
            .collect();
        let frame = encode_frame(self.seq, &entries);
        self.seq = self.seq.wrapping_add(1);
        frame
    }
}

/// Serializes one frame (entries beyond 16 are cut).
pub fn encode_frame(seq: u8, entries: &[SerialEntry]) -> Vec<u8> {
    let entries = &entries[..entries.len().min(MAX_ROBOTS)];
    let mut out = Vec::with_capacity(HEADER + ENTRY * entries.len() + 2);
    out.extend_from_slice(&MAGIC);
    out.push(VERSION);
    out.push(seq);
    out.push(entries.len() as u8);
    for e in entries {
        out.push(e.id);
        out.extend_from_slice(&e.forward_mm_s.to_le_bytes());
        out.extend_from_slice(&e.left_mm_s.to_le_bytes());
        out.extend_from_slice(&e.angular_mrad_s.to_le_bytes());
        out.push(e.kick);
        out.push(u8::from(e.chip) | (u8::from(e.dribbler_on) << 1));
        out.push(e.dribbler);
    }
    let crc = CRC.checksum(&out[2..]);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

/// Parses one whole frame (what the bridge firmware does); never panics.
pub fn decode_frame(bytes: &[u8]) -> Result<(u8, Vec<SerialEntry>), SerialFrameError> {
    if bytes.len() < HEADER + 2 {
        return Err(SerialFrameError::TooShort(bytes.len()));
    }
    if bytes[0..2] != MAGIC {
        return Err(SerialFrameError::BadMagic([bytes[0], bytes[1]]));
    }
    if bytes[2] != VERSION {
        return Err(SerialFrameError::Version(bytes[2]));
    }
    let n = bytes[4] as usize;
    if n > MAX_ROBOTS {
        return Err(SerialFrameError::TooMany(n));
    }
    let want = HEADER + ENTRY * n + 2;
    if bytes.len() != want {
        return Err(SerialFrameError::Length {
            got: bytes.len(),
            want,
        });
    }
    let body_end = want - 2;
    let got = u16::from_le_bytes([bytes[body_end], bytes[body_end + 1]]);
    let computed = CRC.checksum(&bytes[2..body_end]);
    if got != computed {
        return Err(SerialFrameError::Crc {
            got,
            want: computed,
        });
    }
    let i16_at = |o: usize| i16::from_le_bytes([bytes[o], bytes[o + 1]]);
    let entries = (0..n)
        .map(|i| {
            let o = HEADER + ENTRY * i;
            SerialEntry {
                id: bytes[o],
                forward_mm_s: i16_at(o + 1),
                left_mm_s: i16_at(o + 3),
                angular_mrad_s: i16_at(o + 5),
                kick: bytes[o + 7],
                chip: bytes[o + 8] & 1 != 0,
                dribbler_on: bytes[o + 8] & 2 != 0,
                dribbler: bytes[o + 9],
            }
        })
        .collect();
    Ok((bytes[3], entries))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::command::{Kick, RobotCommand};
    use crate::geometry::Vec2;
    use proptest::prelude::*;

    fn sample() -> Commands {
        let mut a = RobotCommand::stop(1);
        a.vel = Vec2::new(1.5, -0.25);
        a.angular = -3.0;
        a.kick = Some(Kick {
            mode: KickMode::Chip,
            speed: 4.2,
        });
        a.dribbler = 1.0;
        Commands {
            robots: vec![a, RobotCommand::stop(7)],
        }
    }

    #[test]
    fn frame_round_trip_and_layout() {
        let mut enc = SerialEncoder::default();
        let bytes = enc.encode(&sample(), 0.0, |_| Some(0.0));
        assert_eq!(bytes.len(), 5 + 20 + 2);
        assert_eq!(&bytes[..5], &[0x54, 0x4B, 1, 0, 2]);
        // Robot 1: forward 1500 mm/s = 0x05DC, left -250 = 0xFF06, angular -3000 = 0xF448.
        assert_eq!(
            &bytes[5..15],
            &[1, 0xDC, 0x05, 0x06, 0xFF, 0x48, 0xF4, 42, 0b11, 255]
        );
        let (seq, entries) = decode_frame(&bytes).unwrap();
        assert_eq!(seq, 0);
        assert_eq!(entries[0].forward_mm_s, 1500);
        assert!(entries[0].chip && entries[0].dribbler_on);
        assert_eq!(
            entries[1],
            SerialEntry {
                id: 7,
                forward_mm_s: 0,
                left_mm_s: 0,
                angular_mrad_s: 0,
                kick: 0,
                chip: false,
                dribbler_on: false,
                dribbler: 0
            }
        );
        // The next frame counts up and does not repeat the kick.
        let (seq, entries) = decode_frame(&enc.encode(&sample(), 0.01, |_| Some(0.0))).unwrap();
        assert_eq!((seq, entries[0].kick), (1, 0));
    }

    #[test]
    fn corrupted_frames_are_refused() {
        let bytes = SerialEncoder::default().encode(&sample(), 0.0, |_| Some(0.0));
        let mut bad = bytes.clone();
        bad[7] ^= 0x10;
        assert!(matches!(
            decode_frame(&bad),
            Err(SerialFrameError::Crc { .. })
        ));
        assert!(matches!(
            decode_frame(&bytes[..10]),
            Err(SerialFrameError::Length { .. })
        ));
        assert!(matches!(
            decode_frame(&[0; 3]),
            Err(SerialFrameError::TooShort(3))
        ));
    }

    /// The frame crosses a real pseudo-terminal pair, as it would a USB serial adapter.
    #[cfg(unix)]
    #[test]
    fn frame_crosses_a_pseudo_terminal() {
        use serialport::SerialPort;
        use std::io::{Read, Write};
        let (mut master, mut slave) = serialport::TTYPort::pair().expect("pty pair");
        let bytes = SerialEncoder::default().encode(&sample(), 0.0, |_| Some(0.0));
        master.write_all(&bytes).unwrap();
        master.flush().unwrap();
        let mut got = vec![0u8; bytes.len()];
        slave
            .set_timeout(std::time::Duration::from_secs(2))
            .unwrap();
        slave.read_exact(&mut got).unwrap();
        assert_eq!(got, bytes);
        assert!(decode_frame(&got).is_ok());
    }

    proptest! {
        #[test]
        fn decoding_random_bytes_never_panics(data in proptest::collection::vec(any::<u8>(), 0..200)) {
            let _ = decode_frame(&data);
        }
    }
}
