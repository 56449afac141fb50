//! Simulated SSL-Vision: `SSL_WrapperPacket`s as grSim sends them, so a tracker sees the same
//! kind of data here as from grSim. Four cameras over the quadrants with views overlapping the
//! centre lines by `overlap` (objects there appear in several frames of one instant, with the
//! same coordinates), geometry on every `geometry_every`-th frame in each camera's packet, and
//! configurable position/orientation noise, packet drops and latency.
//!
//! Camera layout (grSim's `visibleInCam`): 0 = +x/+y, 1 = +x/−y, 2 = −x/−y, 3 = −x/+y
//! quadrant; with 2 cameras 0 = +x, 1 = −x; with 1 camera everything.

use super::world::{SimWorld, gaussian};
use crate::config::{SimVisionConfig, TeamColor};
use crate::geometry::Field;
use crate::physics::BallParams;
use crate::proto::{
    SslBallModelStraightTwoPhase, SslDetectionBall, SslDetectionFrame, SslDetectionRobot,
    SslFieldCircularArc, SslFieldLineSegment, SslFieldShapeType, SslGeometryCameraCalibration,
    SslGeometryData, SslGeometryFieldSize, SslGeometryModels, SslSource, SslWrapperPacket,
    Vector2f,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::VecDeque;

/// A packet and the simulated time at which it is sent.
#[derive(Clone, Debug, PartialEq)]
pub struct Timed {
    pub time: f64,
    pub packet: SslWrapperPacket,
}

pub struct VisionSim {
    cfg: SimVisionConfig,
    geometry: SslGeometryData,
    frame: u32,
    rng: ChaCha8Rng,
    queue: VecDeque<Timed>,
}

impl VisionSim {
    pub fn new(cfg: &SimVisionConfig, field: &Field, ball: &BallParams, seed: u64) -> Self {
        Self {
            cfg: cfg.clone(),
            geometry: geometry(field, ball, cfg.cameras),
            frame: 0,
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_0f_0715),
            queue: VecDeque::new(),
        }
    }

    pub fn geometry(&self) -> &SslGeometryData {
        &self.geometry
    }

    /// Captures the world now and returns every packet whose send time has come.
    pub fn capture(&mut self, world: &SimWorld) -> Vec<Timed> {
        let t = world.time;
        let with_geometry = self.frame % self.cfg.geometry_every == 0;
        for cam in 0..self.cfg.cameras {
            if self.cfg.drop_rate > 0.0 && self.rng.random::<f32>() < self.cfg.drop_rate {
                continue;
            }
            let packet = SslWrapperPacket {
                detection: Some(self.detection(world, cam, t)),
                geometry: with_geometry.then(|| {
                    let mut g = self.geometry.clone();
                    g.calib.retain(|c| c.camera_id == cam);
                    g
                }),
                source: Some(SslSource::Grsim as i32),
            };
            self.queue.push_back(Timed {
                time: t + self.cfg.latency as f64,
                packet,
            });
        }
        self.frame = self.frame.wrapping_add(1);
        let mut out = Vec::new();
        while self.queue.front().is_some_and(|p| p.time <= t + 1e-9) {
            out.extend(self.queue.pop_front());
        }
        out
    }

    fn visible(&self, cam: u32, x: f32, y: f32) -> bool {
        let o = self.cfg.overlap;
        match (self.cfg.cameras, cam) {
            (1, _) => true,
            (2, 0) => x > -o,
            (2, _) => x < o,
            (_, 0) => x > -o && y > -o,
            (_, 1) => x > -o && y < o,
            (_, 2) => x < o && y < o,
            (_, _) => x < o && y > -o,
        }
    }

    fn noisy(&mut self, sigma: f32) -> f32 {
        if sigma > 0.0 {
            sigma * gaussian(&mut self.rng)
        } else {
            0.0
        }
    }

    fn detection(&mut self, world: &SimWorld, cam: u32, t: f64) -> SslDetectionFrame {
        let mut frame = SslDetectionFrame {
            frame_number: self.frame,
            t_capture: t,
            t_sent: t + self.cfg.latency as f64,
            t_capture_camera: None,
            camera_id: cam,
            balls: Vec::new(),
            robots_yellow: Vec::new(),
            robots_blue: Vec::new(),
        };
        let (pn, an) = (self.cfg.pos_noise, self.cfg.angle_noise);
        let b = world.ball;
        if self.visible(cam, b.pos.x, b.pos.y) {
            let x = (b.pos.x + self.noisy(pn)) * 1000.0;
            let y = (b.pos.y + self.noisy(pn)) * 1000.0;
            frame.balls.push(SslDetectionBall {
                confidence: 1.0,
                area: None,
                x,
                y,
                z: None,
                pixel_x: x,
                pixel_y: y,
            });
        }
        for r in world.robots.iter().filter(|r| r.present) {
            if !self.visible(cam, r.pos.x, r.pos.y) {
                continue;
            }
            let x = (r.pos.x + self.noisy(pn)) * 1000.0;
            let y = (r.pos.y + self.noisy(pn)) * 1000.0;
            let d = SslDetectionRobot {
                confidence: 1.0,
                robot_id: Some(r.id),
                x,
                y,
                orientation: Some(super::world::wrap_angle(r.orientation + self.noisy(an))),
                pixel_x: x,
                pixel_y: y,
                height: Some(world.body.height * 1000.0),
            };
            match r.team {
                TeamColor::Blue => frame.robots_blue.push(d),
                TeamColor::Yellow => frame.robots_yellow.push(d),
            }
        }
        frame
    }
}

fn line(
    name: &str,
    t: SslFieldShapeType,
    x1: f32,
    y1: f32,
    x2: f32,
    y2: f32,
) -> SslFieldLineSegment {
    SslFieldLineSegment {
        name: name.into(),
        p1: Vector2f { x: x1, y: y1 },
        p2: Vector2f { x: x2, y: y2 },
        thickness: 10.0,
        r#type: Some(t as i32),
    }
}

/// The geometry packet for `field` (mm), with one calibration per camera above its quadrant.
pub fn geometry(field: &Field, ball: &BallParams, cameras: u32) -> SslGeometryData {
    use SslFieldShapeType as T;
    let mm = |v: f32| (v * 1000.0).round();
    let (hl, hw) = (mm(field.half_length), mm(field.half_width));
    let (dd, dw) = (mm(field.defense_depth), mm(field.defense_width) / 2.0);
    let lines = vec![
        line("TopTouchLine", T::TopTouchLine, -hl, hw, hl, hw),
        line("BottomTouchLine", T::BottomTouchLine, -hl, -hw, hl, -hw),
        line("LeftGoalLine", T::LeftGoalLine, -hl, -hw, -hl, hw),
        line("RightGoalLine", T::RightGoalLine, hl, -hw, hl, hw),
        line("HalfwayLine", T::HalfwayLine, 0.0, -hw, 0.0, hw),
        line("CenterLine", T::CenterLine, -hl, 0.0, hl, 0.0),
        line(
            "LeftPenaltyStretch",
            T::LeftPenaltyStretch,
            -hl + dd,
            -dw,
            -hl + dd,
            dw,
        ),
        line(
            "RightPenaltyStretch",
            T::RightPenaltyStretch,
            hl - dd,
            -dw,
            hl - dd,
            dw,
        ),
        line(
            "LeftFieldLeftPenaltyStretch",
            T::LeftFieldLeftPenaltyStretch,
            -hl,
            -dw,
            -hl + dd,
            -dw,
        ),
        line(
            "LeftFieldRightPenaltyStretch",
            T::LeftFieldRightPenaltyStretch,
            -hl,
            dw,
            -hl + dd,
            dw,
        ),
        line(
            "RightFieldLeftPenaltyStretch",
            T::RightFieldLeftPenaltyStretch,
            hl,
            dw,
            hl - dd,
            dw,
        ),
        line(
            "RightFieldRightPenaltyStretch",
            T::RightFieldRightPenaltyStretch,
            hl,
            -dw,
            hl - dd,
            -dw,
        ),
    ];
    let arc = SslFieldCircularArc {
        name: "CenterCircle".into(),
        center: Vector2f { x: 0.0, y: 0.0 },
        radius: mm(field.center_circle_radius),
        a1: 0.0,
        a2: std::f32::consts::TAU,
        thickness: 10.0,
        r#type: Some(T::CenterCircle as i32),
    };
    let size = SslGeometryFieldSize {
        field_length: (2.0 * hl) as i32,
        field_width: (2.0 * hw) as i32,
        goal_width: mm(field.goal_width) as i32,
        goal_depth: mm(field.goal_depth) as i32,
        boundary_width: mm(field.boundary_width) as i32,
        field_lines: lines,
        field_arcs: vec![arc],
        penalty_area_depth: Some(dd as i32),
        penalty_area_width: Some((2.0 * dw) as i32),
        center_circle_radius: Some(mm(field.center_circle_radius) as i32),
        line_thickness: Some(10),
        goal_center_to_penalty_mark: Some(mm(field.penalty_mark_distance) as i32),
        goal_height: Some(160),
        ball_radius: Some(21.5),
        max_robot_radius: Some(90.0),
        ..Default::default()
    };
    let calib = (0..cameras)
        .map(|id| {
            let (cx, cy) = match (cameras, id) {
                (1, _) => (0.0, 0.0),
                (2, 0) => (hl / 2.0, 0.0),
                (2, _) => (-hl / 2.0, 0.0),
                (_, 0) => (hl / 2.0, hw / 2.0),
                (_, 1) => (hl / 2.0, -hw / 2.0),
                (_, 2) => (-hl / 2.0, -hw / 2.0),
                (_, _) => (-hl / 2.0, hw / 2.0),
            };
            SslGeometryCameraCalibration {
                camera_id: id,
                focal_length: 500.0,
                principal_point_x: 390.0,
                principal_point_y: 290.0,
                distortion: 0.0,
                q0: 0.7,
                q1: -0.7,
                q2: 0.0,
                q3: 0.0,
                tx: -cy,
                ty: cx,
                tz: 3500.0,
                derived_camera_world_tx: Some(cx),
                derived_camera_world_ty: Some(cy),
                derived_camera_world_tz: Some(4000.0),
                pixel_image_width: Some(780),
                pixel_image_height: Some(580),
            }
        })
        .collect();
    SslGeometryData {
        field: size,
        calib,
        models: Some(SslGeometryModels {
            straight_two_phase: Some(SslBallModelStraightTwoPhase {
                acc_slide: -(ball.acc_slide as f64),
                acc_roll: -(ball.acc_roll as f64),
                k_switch: ball.k_switch as f64,
            }),
            chip_fixed_loss: None,
        }),
    }
}
