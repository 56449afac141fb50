//! SSL log files and raw captures: writer → reader round trips (plain, gzip, indexed), the
//! exact on-disk layout, and clear errors for truncated or corrupt files.

use std::io::Cursor;
use std::path::PathBuf;

use tikitaka::io::capture::{CaptureError, CaptureReader, CaptureWriter};
use tikitaka::io::logfile::{LogError, LogReader, LogRecord, LogWriter, MessageType};
use tikitaka::io::{FileFormat, sniff_format};

fn sample() -> Vec<(i64, MessageType, Vec<u8>)> {
    (0..50)
        .map(|i| {
            let kind = match i % 3 {
                0 => MessageType::Vision,
                1 => MessageType::Referee,
                _ => MessageType::Tracker,
            };
            (
                1_700_000_000_000_000_000 + i * 16_000_000,
                kind,
                vec![i as u8; (i * 7 % 90) as usize],
            )
        })
        .collect()
}

fn write_log(index: bool) -> Vec<u8> {
    let mut w = LogWriter::new(Vec::new(), index).unwrap();
    for (t, k, p) in sample() {
        w.write(t, k, &p).unwrap();
    }
    w.finish().unwrap()
}

fn read_all(bytes: &[u8]) -> (Vec<LogRecord>, Option<LogError>) {
    let mut good = Vec::new();
    let mut reader = match LogReader::new(Cursor::new(bytes)) {
        Ok(r) => r,
        Err(e) => return (good, Some(e)),
    };
    for r in reader.by_ref() {
        match r {
            Ok(r) => good.push(r),
            Err(e) => return (good, Some(e)),
        }
    }
    (good, None)
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tikitaka-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn assert_same(records: &[LogRecord]) {
    let got: Vec<_> = records
        .iter()
        .map(|r| (r.t_ns, r.kind, r.payload.clone()))
        .collect();
    assert_eq!(got, sample());
}

#[test]
fn header_and_record_layout_are_big_endian() {
    let mut w = LogWriter::new(Vec::new(), false).unwrap();
    w.write(0x0102030405060708, MessageType::Referee, b"ab")
        .unwrap();
    let bytes = w.finish().unwrap();
    #[rustfmt::skip]
    let expected: &[u8] = &[
        b'S', b'S', b'L', b'_', b'L', b'O', b'G', b'_', b'F', b'I', b'L', b'E',
        0, 0, 0, 1,                     // version 1
        1, 2, 3, 4, 5, 6, 7, 8,         // receive time
        0, 0, 0, 3,                     // type 3: Referee
        0, 0, 0, 2,                     // size
        b'a', b'b',
    ];
    assert_eq!(bytes, expected);
}

#[test]
fn plain_log_round_trips_without_index() {
    let (records, err) = read_all(&write_log(false));
    assert!(err.is_none(), "{err:?}");
    assert_same(&records);
}

#[test]
fn indexed_log_round_trips_and_index_points_at_every_record() {
    let bytes = write_log(true);
    assert!(bytes.ends_with(b"INDEXED"));
    let mut reader = LogReader::new(Cursor::new(&bytes)).unwrap();
    let records: Vec<_> = reader.by_ref().map(|r| r.unwrap()).collect();
    assert_same(&records);
    let index = reader.index().expect("the index was read");
    let offsets: Vec<i64> = records.iter().map(|r| r.offset as i64).collect();
    assert_eq!(index, offsets.as_slice());
    // The back-offset, read from the end like the league's tools do, finds the index record.
    let n = bytes.len();
    let back = i64::from_be_bytes(bytes[n - 15..n - 7].try_into().unwrap()) as usize;
    let index_start = n - back;
    assert_eq!(&bytes[index_start..index_start + 8], &[0; 8], "timestamp 0");
    assert_eq!(
        &bytes[index_start + 8..index_start + 12],
        &6i32.to_be_bytes()
    );
    // Every offset points at a record header whose timestamp matches.
    for (r, &o) in records.iter().zip(index) {
        let o = o as usize;
        assert_eq!(&bytes[o..o + 8], &r.t_ns.to_be_bytes());
    }
}

#[test]
fn gzip_log_round_trips_by_name_and_by_magic() {
    let gz = tmp("round.log.gz");
    let mut w = LogWriter::create(&gz, true).unwrap();
    for (t, k, p) in sample() {
        w.write(t, k, &p).unwrap();
    }
    w.close().unwrap();
    let raw = std::fs::read(&gz).unwrap();
    assert_eq!(&raw[..2], &[0x1f, 0x8b], "the file is gzip");
    assert_eq!(sniff_format(&gz).unwrap(), FileFormat::SslLog);
    let mut reader = LogReader::open(&gz).unwrap();
    let records: Vec<_> = reader.by_ref().map(|r| r.unwrap()).collect();
    assert_same(&records);
    assert_eq!(reader.index().map(<[i64]>::len), Some(50));
    // Renamed without .gz: found by its magic bytes.
    let renamed = tmp("renamed.log");
    std::fs::write(&renamed, &raw).unwrap();
    let records: Vec<_> = LogReader::open(&renamed)
        .unwrap()
        .map(|r| r.unwrap())
        .collect();
    assert_same(&records);
}

#[test]
fn truncated_log_yields_the_good_records_then_an_error_naming_the_offset() {
    let bytes = write_log(false);
    let full = read_all(&bytes).0;
    // Cut at every byte: never a panic, always the complete records before the cut, then
    // exactly one error (unless the cut falls on a record boundary).
    for cut in 0..16 {
        let (good, err) = read_all(&bytes[..cut]);
        assert!(
            good.is_empty() && err.is_some(),
            "a torn file header at {cut}"
        );
    }
    for cut in 16..bytes.len() {
        let (good, err) = read_all(&bytes[..cut]);
        let complete = full
            .iter()
            .filter(|r| r.offset as usize + 16 + r.payload.len() <= cut)
            .count();
        assert_eq!(good.len(), complete, "cut at {cut}");
        assert_eq!(good, full[..complete]);
        let on_boundary = cut == 16 || full.iter().any(|r| r.offset as usize == cut);
        match err {
            None => assert!(on_boundary, "cut at {cut} must be reported"),
            Some(LogError::Truncated { offset, .. }) => {
                let expected = full.get(complete).map_or(16, |r| r.offset);
                assert_eq!(offset, expected, "cut at {cut}");
            }
            Some(e) => panic!("cut at {cut}: unexpected {e}"),
        }
    }
    // The message says where and what.
    let (_, err) = read_all(&bytes[..bytes.len() - 3]);
    let text = err.unwrap().to_string();
    assert!(text.contains("truncated at byte"), "{text}");
}

#[test]
fn truncated_gzip_log_is_an_error_not_a_panic() {
    let path = tmp("cut.log.gz");
    let mut w = LogWriter::create(&path, false).unwrap();
    for (t, k, p) in sample() {
        w.write(t, k, &p).unwrap();
    }
    w.close().unwrap();
    let raw = std::fs::read(&path).unwrap();
    std::fs::write(&path, &raw[..raw.len() / 2]).unwrap();
    let results: Vec<_> = LogReader::open(&path).unwrap().collect();
    assert!(results.len() < 50);
    assert!(results.last().unwrap().is_err(), "ends with an error");
    assert!(results[..results.len() - 1].iter().all(Result::is_ok));
}

#[test]
fn corrupt_headers_give_clear_errors() {
    let err = |bytes: &[u8]| read_all(bytes).1.expect("an error").to_string();
    assert!(err(b"NOT_A_LOG_FILE..").contains("not an SSL log file"));
    let mut v2 = b"SSL_LOG_FILE".to_vec();
    v2.extend_from_slice(&2i32.to_be_bytes());
    assert!(err(&v2).contains("version 2"));

    let mut base = b"SSL_LOG_FILE".to_vec();
    base.extend_from_slice(&1i32.to_be_bytes());
    let record = |size: i32| {
        let mut b = base.clone();
        b.extend_from_slice(&0i64.to_be_bytes());
        b.extend_from_slice(&4i32.to_be_bytes());
        b.extend_from_slice(&size.to_be_bytes());
        b
    };
    let e = read_all(&record(-5)).1.unwrap();
    assert!(
        matches!(
            e,
            LogError::NegativeSize {
                offset: 16,
                size: -5
            }
        ),
        "{e}"
    );
    let e = read_all(&record(i32::MAX)).1.unwrap();
    assert!(matches!(e, LogError::TooLarge { offset: 16, .. }), "{e}");

    // Bytes after the index are refused: the index must be last.
    let mut after = write_log(true);
    after.extend_from_slice(&[0u8; 16]);
    let (good, e) = read_all(&after);
    assert_eq!(good.len(), 50);
    assert!(matches!(e, Some(LogError::AfterIndex { .. })), "{e:?}");

    // An index that points into the middle of a record is refused.
    let mut bad = write_log(true);
    let n = bad.len();
    let back = i64::from_be_bytes(bad[n - 15..n - 7].try_into().unwrap()) as usize;
    let first_offset = n - back + 16;
    bad[first_offset + 7] ^= 1;
    let (_, e) = read_all(&bad);
    assert!(matches!(e, Some(LogError::BadIndex { .. })), "{e:?}");
}

#[test]
fn capture_round_trips_and_reports_truncation() {
    let mut w = CaptureWriter::new(Vec::new());
    w.write(0x1122334455667788, b"xyz").unwrap();
    w.write(5, b"").unwrap();
    w.write(6, &[9; 300]).unwrap();
    let bytes = w.finish().unwrap();
    #[rustfmt::skip]
    assert_eq!(&bytes[..15], &[
        0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11, // u64 LE receive time
        3, 0, 0, 0,                                     // u32 LE length
        b'x', b'y', b'z',
    ]);
    let recs: Vec<_> = CaptureReader::new(Cursor::new(&bytes))
        .map(|r| r.unwrap())
        .collect();
    assert_eq!(recs.len(), 3);
    assert_eq!(
        (recs[0].t_ns, recs[0].payload.as_slice()),
        (0x1122334455667788, &b"xyz"[..])
    );
    assert_eq!(recs[2].offset, 15 + 12);
    assert_eq!(recs[2].payload, vec![9; 300]);

    let results: Vec<_> = CaptureReader::new(Cursor::new(&bytes[..bytes.len() - 1])).collect();
    assert_eq!(results.len(), 3);
    match &results[2] {
        Err(
            e @ CaptureError::Truncated {
                offset: 27,
                needed: 300,
                got: 299,
                ..
            },
        ) => {
            assert!(e.to_string().contains("byte 27"), "{e}")
        }
        other => panic!("expected a truncation error, got {other:?}"),
    }
    let mut huge = 0u64.to_le_bytes().to_vec();
    huge.extend_from_slice(&u32::MAX.to_le_bytes());
    let r: Vec<_> = CaptureReader::new(Cursor::new(huge)).collect();
    assert!(matches!(
        r[..],
        [Err(CaptureError::TooLarge { offset: 0, .. })]
    ));
}

#[test]
fn gzip_capture_round_trips() {
    let path = tmp("cap.bin.gz");
    let mut w = CaptureWriter::create(&path).unwrap();
    for i in 0..20u64 {
        w.write(i, &[i as u8; 10]).unwrap();
    }
    w.close().unwrap();
    assert_eq!(sniff_format(&path).unwrap(), FileFormat::RawCapture);
    let recs: Vec<_> = CaptureReader::open(&path)
        .unwrap()
        .map(|r| r.unwrap())
        .collect();
    assert_eq!(recs.len(), 20);
    assert_eq!(recs[19].payload, vec![19; 10]);
}
