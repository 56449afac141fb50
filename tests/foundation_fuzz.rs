//! Property tests: random, truncated and bit-flipped bytes into every decoder and into the log
//! and capture readers never panic, and readers never claim more records than fit the bytes.

use std::io::Cursor;

use proptest::prelude::*;
use prost::Message;
use tikitaka::io::capture::CaptureReader;
use tikitaka::io::decode::*;
use tikitaka::io::logfile::{LogReader, LogWriter, MessageType};

fn all_decoders(bytes: &[u8]) {
    let _ = decode_vision(bytes);
    let _ = decode_referee(bytes);
    let _ = decode_tracker(bytes);
    let _ = decode_grsim_packet(bytes);
    let _ = decode_robots_status(bytes);
    let _ = decode_robot_control(bytes);
    let _ = decode_robot_control_response(bytes);
    let _ = decode_simulator_command(bytes);
    let _ = decode_simulator_response(bytes);
}

fn real_datagram() -> Vec<u8> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/grsim/geometry.bin");
    CaptureReader::open(std::path::Path::new(path))
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .payload
}

fn log_bytes(records: &[(i64, i32, Vec<u8>)], index: bool) -> Vec<u8> {
    let mut w = LogWriter::new(Vec::new(), index).unwrap();
    for (t, k, p) in records {
        let kind = MessageType::from_i32(*k);
        if kind != MessageType::Index {
            w.write(*t, kind, p).unwrap();
        }
    }
    w.finish().unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn decoders_never_panic_on_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        all_decoders(&bytes);
    }

    #[test]
    fn decoders_never_panic_on_torn_or_flipped_real_packets(cut in 0usize..6000, flip in 0usize..6000, bit in 0u8..8) {
        let mut bytes = real_datagram();
        let cut = cut.min(bytes.len());
        all_decoders(&bytes[..cut]);
        let i = flip % bytes.len();
        bytes[i] ^= 1 << bit;
        all_decoders(&bytes);
    }

    #[test]
    fn decoders_never_panic_on_torn_referee(cut in 0usize..64) {
        let r = tikitaka::proto::Referee { command_counter: 300, ..Default::default() }.encode_to_vec();
        all_decoders(&r[..cut.min(r.len())]);
    }

    #[test]
    fn log_reader_never_panics_on_random_bytes(tail in proptest::collection::vec(any::<u8>(), 0..256), header in any::<bool>()) {
        let mut bytes = if header { b"SSL_LOG_FILE\0\0\0\x01".to_vec() } else { Vec::new() };
        bytes.extend_from_slice(&tail);
        if let Ok(reader) = LogReader::new(Cursor::new(&bytes)) {
            let mut total = 16usize;
            for r in reader {
                match r {
                    Ok(r) => total += 16 + r.payload.len(),
                    Err(_) => break,
                }
            }
            prop_assert!(total <= bytes.len());
        }
    }

    #[test]
    fn log_reader_never_panics_on_torn_or_flipped_logs(
        records in proptest::collection::vec((any::<i64>(), 0i32..8, proptest::collection::vec(any::<u8>(), 0..40)), 0..12),
        index in any::<bool>(),
        cut in any::<proptest::sample::Index>(),
        flip in any::<proptest::sample::Index>(),
        bit in 0u8..8,
    ) {
        let bytes = log_bytes(&records, index);
        let cut = cut.index(bytes.len() + 1);
        let n = LogReader::new(Cursor::new(&bytes[..cut])).map(|r| r.count()).unwrap_or(0);
        prop_assert!(n <= records.len() + 1);
        let mut flipped = bytes.clone();
        let i = flip.index(flipped.len());
        flipped[i] ^= 1 << bit;
        if let Ok(r) = LogReader::new(Cursor::new(&flipped)) {
            for rec in r.flatten() {
                prop_assert!(rec.payload.len() <= flipped.len());
            }
        }
    }

    #[test]
    fn capture_reader_never_panics_on_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..256)) {
        let mut total = 0usize;
        for r in CaptureReader::new(Cursor::new(&bytes)) {
            match r {
                Ok(r) => total += 12 + r.payload.len(),
                Err(_) => break,
            }
        }
        prop_assert!(total <= bytes.len());
    }
}
