//! `log replay` into `log record` over loopback multicast: what is replayed is recorded, with
//! types kept apart by endpoint and the recorded pace (÷ speed) respected.

use std::net::Ipv4Addr;
use std::path::Path;
use std::time::Duration;

use tikitaka::cli::log::{record, replay};
use tikitaka::io::capture::CaptureReader;
use tikitaka::io::logfile::{LogReader, LogWriter, MessageType};
use tikitaka::io::multicast::Endpoint;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn replayed_log_is_recorded_at_the_recorded_pace() {
    let dir = std::env::temp_dir();
    let pid = std::process::id();
    let source = dir.join(format!("tikitaka-replay-src-{pid}.log"));
    let target = dir.join(format!("tikitaka-replay-dst-{pid}.log"));

    let capture = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/grsim/vision_10s.bin"
    );
    let datagrams: Vec<Vec<u8>> = CaptureReader::open(Path::new(capture))
        .unwrap()
        .take(20)
        .map(|r| r.unwrap().payload)
        .collect();
    let referee = {
        use prost::Message;
        tikitaka::proto::Referee {
            command_counter: 7,
            ..Default::default()
        }
        .encode_to_vec()
    };
    let t0 = 1_700_000_000_000_000_000i64;
    let step = 50_000_000; // 50 ms: the 20 datagrams span 0.95 s
    let mut w = LogWriter::create(&source, true).unwrap();
    for (i, d) in datagrams.iter().enumerate() {
        w.write(t0 + i as i64 * step, MessageType::Vision, d)
            .unwrap();
        if i % 10 == 0 {
            w.write(t0 + i as i64 * step, MessageType::Referee, &referee)
                .unwrap();
        }
    }
    w.write(t0, MessageType::Blank, b"").unwrap(); // not replayed
    w.close().unwrap();

    let port = 20_000 + (rand::random::<u16>() % 40_000);
    let lo = Ipv4Addr::LOCALHOST;
    let vision = Endpoint::new(Ipv4Addr::new(224, 5, 23, 98), port).on(lo);
    let referee_ep = Endpoint::new(Ipv4Addr::new(224, 5, 23, 97), port.wrapping_add(1)).on(lo);

    let rec_path = target.clone();
    let recorder = tokio::spawn(async move {
        record(
            &rec_path,
            Some(Duration::from_millis(2500)),
            vision,
            referee_ep,
            true,
        )
        .await
    });
    tokio::time::sleep(Duration::from_millis(300)).await; // let the recorder join
    replay(&source, 2.0, vision, referee_ep, 1).await.unwrap();
    recorder.await.unwrap().unwrap();

    let got: Vec<_> = LogReader::open(&target)
        .unwrap()
        .map(|r| r.unwrap())
        .collect();
    let vis: Vec<_> = got
        .iter()
        .filter(|r| r.kind == MessageType::Vision)
        .collect();
    let refs: Vec<_> = got
        .iter()
        .filter(|r| r.kind == MessageType::Referee)
        .collect();
    assert_eq!(
        vis.len(),
        20,
        "all vision datagrams recorded (route 224.0.0.0/4 to lo if none arrive)"
    );
    assert_eq!(refs.len(), 2);
    for (r, d) in vis.iter().zip(&datagrams) {
        assert_eq!(&r.payload, d, "bytes unchanged, order kept");
    }
    assert!(refs.iter().all(|r| r.payload == referee));
    // 0.95 s recorded at speed 2: at least 0.475 s between the first and last arrival.
    let span = (vis[19].t_ns - vis[0].t_ns) as f64 * 1e-9;
    assert!(span >= 0.47, "replay kept the pace: span {span:.3} s");
    assert!(span < 5.0, "span {span:.3} s");
    let _ = std::fs::remove_file(source);
    let _ = std::fs::remove_file(target);
}

#[tokio::test]
async fn replay_refuses_a_bad_speed() {
    let ep = Endpoint::new(Ipv4Addr::new(224, 5, 23, 96), 1).on(Ipv4Addr::LOCALHOST);
    let err = replay(Path::new("/nonexistent"), 0.0, ep, ep, 1)
        .await
        .unwrap_err();
    assert!(err.to_string().contains("--speed"), "{err}");
}
