//! Decodes the grSim vision capture (bytes that nobody in this project wrote) and checks what
//! the capture's README says is in it.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use tikitaka::io::capture::CaptureReader;
use tikitaka::io::decode::{Counters, decode_vision};
use tikitaka::proto::SslWrapperPacket;

fn data(name: &str) -> std::path::PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/grsim/")).join(name)
}

fn capture(name: &str) -> Vec<(u64, Vec<u8>)> {
    CaptureReader::open(&data(name))
        .expect("open the capture")
        .map(|r| {
            let r = r.expect("a well-formed capture");
            (r.t_ns, r.payload)
        })
        .collect()
}

fn packets(name: &str) -> Vec<SslWrapperPacket> {
    let mut counters = Counters::default();
    let out: Vec<_> = capture(name)
        .iter()
        .filter_map(|(_, p)| counters.decode(p, decode_vision))
        .collect();
    assert_eq!(counters.bad, 0, "every grSim datagram decodes: {counters}");
    out
}

#[test]
fn vision_capture_has_589_frames_of_four_cameras() {
    let pk = packets("vision_10s.bin");
    assert_eq!(pk.len(), 2356);
    let mut per_camera: BTreeMap<u32, BTreeSet<u32>> = BTreeMap::new();
    for p in &pk {
        let d = p
            .detection
            .as_ref()
            .expect("grSim always sends a detection");
        per_camera
            .entry(d.camera_id)
            .or_default()
            .insert(d.frame_number);
    }
    assert_eq!(per_camera.keys().copied().collect::<Vec<_>>(), [0, 1, 2, 3]);
    let expected: BTreeSet<u32> = (26806..=27394).collect();
    assert_eq!(expected.len(), 589);
    for (cam, frames) in &per_camera {
        assert_eq!(
            frames, &expected,
            "camera {cam} has every frame 26806..=27394"
        );
    }
}

#[test]
fn vision_capture_geometry_is_division_a_with_grsim_ball_model() {
    let pk = packets("vision_10s.bin");
    let geo: Vec<_> = pk.iter().filter_map(|p| p.geometry.as_ref()).collect();
    assert_eq!(geo.len(), 80);
    for g in geo {
        assert_eq!(g.field.field_length, 12000);
        assert_eq!(g.field.field_width, 9000);
        assert_eq!(g.field.goal_width, 1800);
        assert_eq!(g.field.goal_depth, 180);
        let m = g
            .models
            .as_ref()
            .and_then(|m| m.straight_two_phase.as_ref())
            .expect("grSim advertises the two-phase ball model");
        assert_eq!((m.acc_slide, m.acc_roll, m.k_switch), (-14.0, -0.7, 0.7));
        assert_eq!(g.calib.len(), 1, "each camera sends its own calibration");
    }
}

#[test]
fn geometry_capture_has_one_frame_with_four_calibrations() {
    let pk = packets("geometry.bin");
    assert_eq!(pk.len(), 4);
    let cams: Vec<u32> = pk
        .iter()
        .map(|p| {
            p.geometry
                .as_ref()
                .expect("geometry in every datagram")
                .calib[0]
                .camera_id
        })
        .collect();
    assert_eq!(cams, [0, 1, 2, 3]);
    let f = &pk[0].geometry.as_ref().unwrap().field;
    assert_eq!(f.field_lines.len(), 18);
    assert_eq!(f.field_arcs.len(), 1);
    assert!((f.field_arcs[0].radius - 495.0).abs() < 1e-3);
}

#[test]
fn ball_comes_to_rest_after_its_first_roll() {
    // README: the ball placed at t = 1 s rolls and is at rest by ≈4.1 s at (−1.62, −1.53) m.
    let pk = packets("vision_10s.bin");
    let t0 = pk[0].detection.as_ref().unwrap().t_capture;
    let mut checked = 0;
    for p in &pk {
        let d = p.detection.as_ref().unwrap();
        let t = d.t_capture - t0;
        if (4.45..=4.55).contains(&t) {
            for b in &d.balls {
                let (x, y) = (b.x as f64 / 1000.0, b.y as f64 / 1000.0);
                let err = ((x + 1.62).powi(2) + (y + 1.53).powi(2)).sqrt();
                assert!(err < 0.03, "ball at ({x:.3}, {y:.3}) at t = {t:.3} s");
                checked += 1;
            }
        }
    }
    assert!(
        checked >= 5,
        "the ball is seen around t = 4.5 s ({checked} detections)"
    );
    // And it did move: at t = 1.5 s it is still rolling, far from its rest point.
    let moving = pk.iter().find_map(|p| {
        let d = p.detection.as_ref().unwrap();
        ((d.t_capture - t0 - 1.5).abs() < 0.01)
            .then(|| d.balls.first().copied())
            .flatten()
    });
    let b = moving.expect("ball seen at t = 1.5 s");
    assert!(
        (b.x / 1000.0 + 1.62).abs() > 1.0,
        "ball at x = {} mm at 1.5 s",
        b.x
    );
}

#[test]
fn receive_times_increase_and_span_ten_seconds() {
    let cap = capture("vision_10s.bin");
    assert!(cap.windows(2).all(|w| w[0].0 <= w[1].0));
    let span = (cap.last().unwrap().0 - cap[0].0) as f64 * 1e-9;
    assert!((span - 9.992).abs() < 0.01, "span {span}");
}

#[test]
fn reencoding_grsim_bytes_gives_the_same_bytes() {
    // prost writes fields in tag order like the C++ library grSim uses, so a decoded packet
    // re-encodes to exactly the bytes on the wire: nothing is lost or reinterpreted.
    use prost::Message;
    for (_, bytes) in capture("vision_10s.bin").iter().take(200) {
        let p = decode_vision(bytes).unwrap();
        assert_eq!(&p.encode_to_vec(), bytes);
    }
}

#[test]
fn counters_count_and_skip_malformed_packets() {
    let cap = capture("geometry.bin");
    let mut c = Counters::default();
    assert!(c.decode(&cap[0].1, decode_vision).is_some());
    assert!(c.decode(&[0xff, 0xff, 0xff], decode_vision).is_none());
    assert!(
        c.decode(&cap[0].1[..100], decode_vision).is_none(),
        "a torn datagram"
    );
    assert!(c.decode(&[], decode_vision).is_none(), "an empty wrapper");
    assert_eq!((c.good, c.bad, c.total()), (1, 3, 4));
    let last = c.last_error.clone().unwrap();
    assert!(last.contains("SSL_WrapperPacket"), "{last}");
    assert!(c.to_string().starts_with("1 good, 3 bad"), "{c}");
}
