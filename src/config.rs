//! Typed configuration, loaded from TOML.
//!
//! `config/default.toml` (built into the binary) is the base layer and documents every key;
//! files given with `--config` are layered over it and need only the keys they change. The Rust
//! `Default` impls below hold the same values (a test keeps them equal), so a partial file is
//! valid on its own and every layer is checked by itself: an unknown key or a wrong type is
//! reported with the file, the key and the line where it stands.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::net::Ipv4Addr;
use std::path::{Path, PathBuf};

/// The built-in defaults, with a comment per key.
pub const DEFAULT_TOML: &str = include_str!("../config/default.toml");
/// Name under which errors in the built-in defaults are reported.
pub const DEFAULT_NAME: &str = "config/default.toml (built in)";

/// Everything the program can be told.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    pub team: TeamConfig,
    pub network: NetworkConfig,
    pub radio: RadioConfig,
    pub field: FieldConfig,
    pub robot: RobotConfig,
    pub opponent: OpponentConfig,
    pub kick: KickConfig,
    pub ball: BallConfig,
    pub pass: PassConfig,
    pub tracker: TrackerConfig,
    pub game: GameConfig,
    pub sim: SimConfig,
    pub score: ScoreConfig,
    pub view: ViewConfig,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum TeamColor {
    Blue,
    Yellow,
}

impl TeamColor {
    pub fn other(self) -> Self {
        match self {
            TeamColor::Blue => TeamColor::Yellow,
            TeamColor::Yellow => TeamColor::Blue,
        }
    }
}

/// Which half we defend.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SideChoice {
    /// Our goal at −x.
    Negative,
    /// Our goal at +x.
    Positive,
    /// Follow the referee's `blue_team_on_positive_half`; −x until it has said.
    Referee,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TeamConfig {
    pub color: TeamColor,
    pub side: SideChoice,
    /// The AI `run` plays: "ai" (ours) or a sparring team ("baseline", "press", "zone", "idle").
    pub ai: String,
}

impl Default for TeamConfig {
    fn default() -> Self {
        Self {
            color: TeamColor::Blue,
            side: SideChoice::Referee,
            ai: "ai".into(),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NetworkConfig {
    pub interface: Ipv4Addr,
    pub vision_group: Ipv4Addr,
    pub vision_port: u16,
    pub referee_group: Ipv4Addr,
    pub referee_port: u16,
    pub tracker_port: u16,
    pub simulator_host: String,
    pub grsim_command_port: u16,
    pub grsim_status_port_blue: u16,
    pub grsim_status_port_yellow: u16,
    pub simulation_control_port: u16,
    pub simulation_blue_port: u16,
    pub simulation_yellow_port: u16,
}

impl Default for NetworkConfig {
    fn default() -> Self {
        Self {
            interface: Ipv4Addr::LOCALHOST,
            vision_group: Ipv4Addr::new(224, 5, 23, 2),
            vision_port: 10006,
            referee_group: Ipv4Addr::new(224, 5, 23, 1),
            referee_port: 10003,
            tracker_port: 10010,
            simulator_host: "127.0.0.1".into(),
            grsim_command_port: 20011,
            grsim_status_port_blue: 30011,
            grsim_status_port_yellow: 30012,
            simulation_control_port: 10300,
            simulation_blue_port: 10301,
            simulation_yellow_port: 10302,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RadioBackend {
    Grsim,
    Simulation,
    Serial,
    None,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RadioConfig {
    pub backend: RadioBackend,
    pub rate_hz: f64,
    pub serial_device: String,
    pub serial_baud: u32,
    pub vision_timeout: f64,
    /// Seconds a kick request that stays set is held off after it was sent once (see
    /// `io::radio::KickLatch`).
    pub kick_rearm: f64,
}

impl Default for RadioConfig {
    fn default() -> Self {
        Self {
            backend: RadioBackend::Grsim,
            rate_hz: 60.0,
            serial_device: "/dev/ttyUSB0".into(),
            serial_baud: 115200,
            vision_timeout: 0.1,
            kick_rearm: crate::io::radio::KICK_REARM,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Division {
    A,
    B,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FieldConfig {
    pub division: Division,
    pub use_geometry: bool,
    pub length: f32,
    pub width: f32,
    pub goal_width: f32,
    pub goal_depth: f32,
    pub defense_depth: f32,
    pub defense_width: f32,
    pub boundary_width: f32,
    pub penalty_mark_distance: f32,
    pub center_circle_radius: f32,
    pub max_robots: u32,
}

impl Default for FieldConfig {
    fn default() -> Self {
        Self {
            division: Division::A,
            use_geometry: true,
            length: 12.0,
            width: 9.0,
            goal_width: 1.8,
            goal_depth: 0.18,
            defense_depth: 1.8,
            defense_width: 3.6,
            boundary_width: 0.3,
            penalty_mark_distance: 8.0,
            center_circle_radius: 0.5,
            max_robots: 11,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotConfig {
    pub vel_max: f32,
    pub acc_max: f32,
    pub vel_max_w: f32,
    pub acc_max_w: f32,
    pub radius: f32,
    pub height: f32,
    pub kicker_offset: f32,
    /// Fastest turn (rad/s) while pivoting round a ball held on the dribbler.
    pub pivot_turn: f32,
    /// Time (s) from a command until the robot is seen to follow it (vision latency, radio,
    /// motors): the rule guard brakes before a forbidden zone this much earlier.
    pub reaction_time: f32,
}

impl Default for RobotConfig {
    fn default() -> Self {
        Self {
            vel_max: 3.0,
            acc_max: 4.0,
            vel_max_w: 15.0,
            acc_max_w: 15.0,
            radius: 0.09,
            height: 0.15,
            kicker_offset: 0.073,
            pivot_turn: 5.0,
            reaction_time: 0.1,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OpponentConfig {
    pub vel_max: f32,
    pub acc_max: f32,
}

impl Default for OpponentConfig {
    fn default() -> Self {
        Self {
            vel_max: 3.0,
            acc_max: 4.5,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KickConfig {
    pub flat_max_speed: f32,
    pub min_speed: f32,
    pub chip_max_speed: f32,
    /// Ball speed leaving the kicker per m/s of kick command (the kicker's loss).
    pub efficiency: f32,
}

impl Default for KickConfig {
    fn default() -> Self {
        Self {
            flat_max_speed: 6.5,
            min_speed: 0.5,
            chip_max_speed: 5.0,
            efficiency: 0.975,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BallConfig {
    pub acc_slide: f32,
    pub acc_roll: f32,
    pub k_switch: f32,
    pub stop_speed: f32,
    pub use_geometry_models: bool,
    pub chip: ChipConfig,
}

impl Default for BallConfig {
    fn default() -> Self {
        Self {
            acc_slide: 10.3,
            acc_roll: 0.7,
            k_switch: 0.714_285_7,
            stop_speed: 0.01,
            use_geometry_models: false,
            chip: ChipConfig::default(),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ChipConfig {
    pub angle_deg: f32,
    pub damping_z: f32,
    pub damping_xy_first_hop: f32,
    pub damping_xy_other_hops: f32,
    pub min_hop_height: f32,
    pub gravity: f32,
}

impl Default for ChipConfig {
    fn default() -> Self {
        Self {
            angle_deg: 45.0,
            damping_z: 0.42,
            damping_xy_first_hop: 0.6,
            damping_xy_other_hops: 0.96,
            min_hop_height: 0.01,
            gravity: 9.81,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SweepBackend {
    Auto,
    Cpu,
    Gpu,
    Reference,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum KickMode {
    Flat,
    Chip,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PassConfig {
    pub backend: SweepBackend,
    pub modes: Vec<KickMode>,
    pub directions: u32,
    pub speeds: u32,
    pub dt: f32,
    pub max_robots: u32,
    pub margin: f32,
    pub edge_margin: f32,
    pub edge_margin_per_m: f32,
    pub robust_directions: bool,
    pub goalie_receives_in_defense_area: bool,
    /// In `run`, sweep on a worker thread and use its newest result (the tick never waits);
    /// false: in the tick, used a tick later, as the embedded simulator always does.
    pub sweep_worker: bool,
    pub progress_weight: f32,
    /// Supporters move from the shape's spots to nearby points that offer an open pass
    /// (`ai::support`).
    pub supporters_seek_open: bool,
    /// Drop flat passes whose ball would hit a robot's body on the way (`ai::attack::lane_blocked`).
    pub body_check: bool,
}

impl Default for PassConfig {
    fn default() -> Self {
        Self {
            backend: SweepBackend::Auto,
            modes: vec![KickMode::Flat, KickMode::Chip],
            directions: 128,
            speeds: 16,
            dt: 1.0 / 60.0,
            max_robots: 24,
            margin: 0.1,
            edge_margin: 0.1,
            edge_margin_per_m: 0.035,
            robust_directions: false,
            goalie_receives_in_defense_area: false,
            sweep_worker: true,
            progress_weight: 0.3,
            supporters_seek_open: false,
            body_check: true,
        }
    }
}

/// The vision tracker (`world::tracker`): noise models, gates, timeouts, latency, kicks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackerConfig {
    pub vision_latency: f64,
    pub max_clock_skew: f64,
    pub field_margin: f32,
    pub min_confidence: f32,
    pub robot_timeout: f64,
    pub ball_timeout: f64,
    pub max_measurement_delay: f64,
    pub robot_pos_noise: f32,
    pub robot_angle_noise: f32,
    pub robot_acc_noise: f32,
    pub robot_angular_acc_noise: f32,
    pub ball_pos_noise: f32,
    pub ball_acc_noise: f32,
    pub ball_acc_noise_near_robot: f32,
    pub gate_sigmas: f32,
    pub robot_gate_min: f32,
    pub ball_gate_min: f32,
    pub reinit_after: u32,
    pub use_commands: bool,
    pub kick_dv: f32,
    pub kick_robot_distance: f32,
    pub kick_fit_samples: u32,
    pub kick_fit_tolerance: f32,
    pub chip_min_height: f32,
}

impl Default for TrackerConfig {
    fn default() -> Self {
        Self {
            vision_latency: 0.0,
            max_clock_skew: 1.0,
            field_margin: 0.3,
            min_confidence: 0.1,
            robot_timeout: 0.5,
            ball_timeout: 1.0,
            max_measurement_delay: 0.1,
            robot_pos_noise: 0.003,
            robot_angle_noise: 0.02,
            robot_acc_noise: 4.0,
            robot_angular_acc_noise: 30.0,
            ball_pos_noise: 0.003,
            ball_acc_noise: 2.0,
            ball_acc_noise_near_robot: 30.0,
            gate_sigmas: 5.0,
            robot_gate_min: 0.15,
            ball_gate_min: 0.3,
            reinit_after: 5,
            use_commands: true,
            kick_dv: 0.8,
            kick_robot_distance: 0.2,
            kick_fit_samples: 4,
            kick_fit_tolerance: 0.02,
            chip_min_height: 0.05,
        }
    }
}

/// The referee state machine (`world::game`): the rule numbers it needs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GameConfig {
    pub ball_moved_distance: f32,
    pub free_kick_time: f64,
    pub kickoff_time: f64,
    pub stop_max_speed: f32,
    pub stop_ball_distance: f32,
    /// No referee packet for this long (s) after one was seen: the live team holds a safe state.
    pub referee_timeout: f64,
    /// A command counter that went backwards is believed (a restarted game controller) only
    /// after the referee kept to it for this long (s); until then the last state holds.
    pub counter_regress_confirm: f64,
}

impl Default for GameConfig {
    fn default() -> Self {
        Self {
            ball_moved_distance: 0.05,
            free_kick_time: 10.0,
            kickoff_time: 10.0,
            stop_max_speed: 1.5,
            stop_ball_distance: 0.5,
            referee_timeout: 2.0,
            counter_regress_confirm: 1.0,
        }
    }
}

/// The embedded simulator (`tikitaka sim`, `tikitaka match`): its physics, vision and the
/// automatic game controller. Defaults follow grSim's default configuration, so what works
/// here works there.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimConfig {
    pub division: Division,
    pub seed: u64,
    pub step_hz: u32,
    pub tick_hz: u32,
    pub vel_max: f32,
    pub acc_max: f32,
    pub vel_max_w: f32,
    pub acc_max_w: f32,
    pub kick_max_speed: f32,
    pub kick_efficiency: f32,
    pub kick_speed_noise: f32,
    pub kick_angle_noise: f32,
    pub dribble_max_speed: f32,
    pub dribble_max_turn: f32,
    pub ball_radius: f32,
    pub ball_robot_restitution: f32,
    pub ball_wall_restitution: f32,
    pub vision: SimVisionConfig,
    pub referee: SimRefereeConfig,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            division: Division::A,
            seed: 1,
            step_hz: 120,
            tick_hz: 60,
            vel_max: 5.0,
            acc_max: 4.0,
            vel_max_w: 20.0,
            acc_max_w: 50.0,
            kick_max_speed: 10.0,
            kick_efficiency: 0.97,
            kick_speed_noise: 0.01,
            kick_angle_noise: 0.005,
            dribble_max_speed: 2.0,
            dribble_max_turn: 8.0,
            ball_radius: 0.0215,
            ball_robot_restitution: 0.5,
            ball_wall_restitution: 0.6,
            vision: SimVisionConfig::default(),
            referee: SimRefereeConfig::default(),
        }
    }
}

/// What the simulated SSL-Vision sends.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimVisionConfig {
    pub cameras: u32,
    pub overlap: f32,
    pub geometry_every: u32,
    pub pos_noise: f32,
    pub angle_noise: f32,
    pub drop_rate: f32,
    pub latency: f32,
}

impl Default for SimVisionConfig {
    fn default() -> Self {
        Self {
            cameras: 4,
            overlap: 0.2,
            geometry_every: 30,
            pos_noise: 0.0,
            angle_noise: 0.0,
            drop_rate: 0.0,
            latency: 0.0,
        }
    }
}

/// The automatic game controller that referees self-play.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimRefereeConfig {
    pub half_seconds: f32,
    pub half_time_seconds: f32,
    pub prepare_seconds: f32,
    pub stop_seconds: f32,
    pub placement_seconds: f32,
    pub free_kick_seconds: f32,
    pub no_progress_seconds: f32,
    pub keeper_hold_seconds: f32,
    pub grace_seconds: f32,
    pub send_referee: bool,
}

impl Default for SimRefereeConfig {
    fn default() -> Self {
        Self {
            half_seconds: 300.0,
            half_time_seconds: 10.0,
            prepare_seconds: 3.0,
            stop_seconds: 2.0,
            placement_seconds: 30.0,
            free_kick_seconds: 10.0,
            no_progress_seconds: 10.0,
            keeper_hold_seconds: 10.0,
            grace_seconds: 2.0,
            send_referee: true,
        }
    }
}

impl SimConfig {
    fn validate(&self) -> Vec<(String, String)> {
        let mut errors = Vec::new();
        let mut check = |ok: bool, key: &str, message: String| {
            if !ok {
                errors.push((format!("sim.{key}"), message));
            }
        };
        for (k, v) in [
            ("vel_max", self.vel_max),
            ("acc_max", self.acc_max),
            ("vel_max_w", self.vel_max_w),
            ("acc_max_w", self.acc_max_w),
            ("kick_max_speed", self.kick_max_speed),
            ("kick_efficiency", self.kick_efficiency),
            ("dribble_max_speed", self.dribble_max_speed),
            ("dribble_max_turn", self.dribble_max_turn),
            ("ball_radius", self.ball_radius),
            ("referee.half_seconds", self.referee.half_seconds),
            ("referee.placement_seconds", self.referee.placement_seconds),
            ("referee.free_kick_seconds", self.referee.free_kick_seconds),
            (
                "referee.no_progress_seconds",
                self.referee.no_progress_seconds,
            ),
            (
                "referee.keeper_hold_seconds",
                self.referee.keeper_hold_seconds,
            ),
        ] {
            check(
                v.is_finite() && v > 0.0,
                k,
                format!("must be a positive number, is {v}"),
            );
        }
        for (k, v) in [
            ("referee.half_time_seconds", self.referee.half_time_seconds),
            ("referee.prepare_seconds", self.referee.prepare_seconds),
            ("referee.stop_seconds", self.referee.stop_seconds),
            ("referee.grace_seconds", self.referee.grace_seconds),
            ("kick_speed_noise", self.kick_speed_noise),
            ("kick_angle_noise", self.kick_angle_noise),
            ("vision.overlap", self.vision.overlap),
            ("vision.pos_noise", self.vision.pos_noise),
            ("vision.angle_noise", self.vision.angle_noise),
            ("vision.latency", self.vision.latency),
        ] {
            check(
                v.is_finite() && v >= 0.0,
                k,
                format!("must be >= 0, is {v}"),
            );
        }
        check(
            self.kick_efficiency <= 1.0,
            "kick_efficiency",
            format!("must be in (0, 1], is {}", self.kick_efficiency),
        );
        for (k, v) in [
            ("ball_robot_restitution", self.ball_robot_restitution),
            ("ball_wall_restitution", self.ball_wall_restitution),
            ("vision.drop_rate", self.vision.drop_rate),
        ] {
            check(
                (0.0..=1.0).contains(&v),
                k,
                format!("must be in [0, 1], is {v}"),
            );
        }
        check(
            (60..=10_000).contains(&self.step_hz),
            "step_hz",
            format!(
                "must be 60..=10000 (a step of 1/60 s or smaller), is {}",
                self.step_hz
            ),
        );
        check(
            self.tick_hz >= 1 && self.step_hz % self.tick_hz == 0,
            "tick_hz",
            format!(
                "must divide step_hz ({}), is {}",
                self.step_hz, self.tick_hz
            ),
        );
        check(
            matches!(self.vision.cameras, 1 | 2 | 4),
            "vision.cameras",
            format!("must be 1, 2 or 4, is {}", self.vision.cameras),
        );
        check(
            self.vision.geometry_every >= 1,
            "vision.geometry_every",
            "must be >= 1".into(),
        );
        errors
    }
}

/// Which scorer values the feasible set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ScorerKind {
    Linear,
    Mlp,
}

/// `[view]`: the web viewer that `run`, `sim`, `match --realtime`, `referee` and `view` serve
/// (see `view::`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ViewConfig {
    /// Serve the viewer at all.
    pub enabled: bool,
    /// Address of its web server; 127.0.0.1 keeps it on this machine.
    pub addr: std::net::SocketAddr,
    /// Frames per second sent to a page at most.
    pub rate_hz: f32,
    /// Best-scored members of the feasible set drawn per frame at most.
    pub max_feasible: usize,
    /// AI layers written into a recorded SSL log per second at most (`match --record`).
    pub record_hz: f32,
}

impl Default for ViewConfig {
    fn default() -> Self {
        Self {
            enabled: true,
            addr: std::net::SocketAddr::from(([127, 0, 0, 1], 8084)),
            rate_hz: 30.0,
            max_feasible: 1024,
            record_hz: 10.0,
        }
    }
}

/// `[score]`: the scorer of the feasible set and its learning (see `score::`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScoreConfig {
    pub kind: ScorerKind,
    pub weights: Vec<f32>,
    pub bias: f32,
    pub model: PathBuf,
    pub hidden: Vec<usize>,
    pub gamma: f32,
    pub lr: f64,
    pub epsilon: f32,
    pub batch: usize,
    pub target_sync: usize,
    pub replay_capacity: usize,
    pub seed: u64,
}

impl Default for ScoreConfig {
    fn default() -> Self {
        Self {
            kind: ScorerKind::Mlp,
            weights: vec![-0.5, 1.0, 1.5, -1.0, -0.3, 0.8, 0.0, 0.0, 0.0],
            bias: 0.0,
            model: PathBuf::from("models/score_mlp.bpk"),
            hidden: vec![32, 16],
            gamma: 0.9,
            lr: 1e-3,
            epsilon: 0.1,
            batch: 64,
            target_sync: 200,
            replay_capacity: 50_000,
            seed: 7,
        }
    }
}

impl ScoreConfig {
    /// The model path as given when it exists (relative to the working directory), else
    /// relative to the crate root (so the shipped model is found from anywhere in a checkout).
    pub fn resolved_model_path(&self) -> PathBuf {
        if self.model.is_absolute() || self.model.exists() {
            self.model.clone()
        } else {
            let in_repo = repo_path(&self.model);
            if in_repo.exists() {
                in_repo
            } else {
                self.model.clone()
            }
        }
    }

    fn validate(&self, errors: &mut Vec<(String, String)>) {
        let mut check = |ok: bool, key: &str, message: String| {
            if !ok {
                errors.push((format!("score.{key}"), message));
            }
        };
        let n = crate::pass::N_FEATURES;
        check(
            self.weights.len() == n,
            "weights",
            format!(
                "needs one weight per feature ({n}), has {}",
                self.weights.len()
            ),
        );
        check(
            !self.hidden.is_empty() && self.hidden.iter().all(|&h| (1..=1024).contains(&h)),
            "hidden",
            format!(
                "needs 1..=1024 units per layer and at least one layer, is {:?}",
                self.hidden
            ),
        );
        check(
            (0.0..1.0).contains(&self.gamma),
            "gamma",
            format!("must be in [0, 1), is {}", self.gamma),
        );
        check(
            self.lr.is_finite() && self.lr > 0.0,
            "lr",
            format!("must be a positive number, is {}", self.lr),
        );
        check(
            (0.0..=1.0).contains(&self.epsilon),
            "epsilon",
            format!("must be in [0, 1], is {}", self.epsilon),
        );
        check(self.batch >= 1, "batch", "must be at least 1".into());
        check(
            self.target_sync >= 1,
            "target_sync",
            "must be at least 1".into(),
        );
        check(
            self.replay_capacity >= 1,
            "replay_capacity",
            "must be at least 1".into(),
        );
    }
}

/// A configuration error, naming where it comes from.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("cannot read config file {file}: {source}")]
    Read {
        file: PathBuf,
        source: std::io::Error,
    },
    /// Syntax errors, unknown keys, wrong types: toml's message carries line, column and key.
    #[error("in config file {file}: {message}")]
    Parse { file: String, message: String },
    /// A value out of its range.
    #[error("in config file {file}{line}: key `{key}`: {message}", line = line.map(|l| format!(", line {l}")).unwrap_or_default())]
    Invalid {
        file: String,
        line: Option<usize>,
        key: String,
        message: String,
    },
}

/// One source of configuration text.
struct Layer {
    name: String,
    text: String,
}

impl Config {
    /// The built-in defaults only.
    pub fn builtin() -> Result<Self, ConfigError> {
        Self::load_layers(Vec::new())
    }

    /// The built-in defaults with the given files layered over them, in order.
    pub fn load(files: &[PathBuf]) -> Result<Self, ConfigError> {
        let mut layers = Vec::new();
        for file in files {
            let text = std::fs::read_to_string(file).map_err(|source| ConfigError::Read {
                file: file.clone(),
                source,
            })?;
            layers.push(Layer {
                name: file.display().to_string(),
                text,
            });
        }
        Self::load_layers(layers)
    }

    /// Parses configuration text as if it were one file layered over the defaults (tests, scenes).
    pub fn from_toml_str(name: &str, text: &str) -> Result<Self, ConfigError> {
        Self::load_layers(vec![Layer {
            name: name.into(),
            text: text.into(),
        }])
    }

    fn load_layers(extra: Vec<Layer>) -> Result<Self, ConfigError> {
        let mut layers = vec![Layer {
            name: DEFAULT_NAME.into(),
            text: DEFAULT_TOML.into(),
        }];
        layers.extend(extra);
        let mut merged = toml::Table::new();
        for layer in &layers {
            // Each layer alone must be a valid (partial) config: this is where unknown keys and
            // wrong types are caught with the layer's own line numbers.
            toml::from_str::<Config>(&layer.text).map_err(|e| ConfigError::Parse {
                file: layer.name.clone(),
                message: e.to_string(),
            })?;
            let table: toml::Table =
                toml::from_str(&layer.text).map_err(|e| ConfigError::Parse {
                    file: layer.name.clone(),
                    message: e.to_string(),
                })?;
            merge_tables(&mut merged, table);
        }
        let config: Config =
            merged
                .try_into()
                .map_err(|e: toml::de::Error| ConfigError::Parse {
                    file: "(merged layers)".into(),
                    message: e.to_string(),
                })?;
        if let Some((key, message)) = config.validate().into_iter().next() {
            let (file, line) = locate_key(&layers, &key);
            return Err(ConfigError::Invalid {
                file,
                line,
                key,
                message,
            });
        }
        Ok(config)
    }

    /// Range checks across the whole config: (dotted key, what is wrong) for each problem.
    pub fn validate(&self) -> Vec<(String, String)> {
        let mut errors = Vec::new();
        let mut positive = |key: &str, v: f64| {
            if !(v.is_finite() && v > 0.0) {
                errors.push((
                    key.to_string(),
                    format!("must be a positive number, is {v}"),
                ));
            }
        };
        positive("radio.rate_hz", self.radio.rate_hz);
        positive("radio.vision_timeout", self.radio.vision_timeout);
        positive("radio.kick_rearm", self.radio.kick_rearm);
        let f = &self.field;
        for (k, v) in [
            ("field.length", f.length),
            ("field.width", f.width),
            ("field.goal_width", f.goal_width),
            ("field.goal_depth", f.goal_depth),
            ("field.defense_depth", f.defense_depth),
            ("field.defense_width", f.defense_width),
            ("field.penalty_mark_distance", f.penalty_mark_distance),
            ("field.center_circle_radius", f.center_circle_radius),
        ] {
            positive(k, v as f64);
        }
        let r = &self.robot;
        for (k, v) in [
            ("robot.vel_max", r.vel_max),
            ("robot.acc_max", r.acc_max),
            ("robot.vel_max_w", r.vel_max_w),
            ("robot.acc_max_w", r.acc_max_w),
            ("robot.radius", r.radius),
            ("robot.height", r.height),
            ("robot.kicker_offset", r.kicker_offset),
            ("robot.pivot_turn", r.pivot_turn),
            ("robot.reaction_time", r.reaction_time),
            ("opponent.vel_max", self.opponent.vel_max),
            ("opponent.acc_max", self.opponent.acc_max),
            ("kick.flat_max_speed", self.kick.flat_max_speed),
            ("kick.min_speed", self.kick.min_speed),
            ("kick.chip_max_speed", self.kick.chip_max_speed),
            ("ball.acc_slide", self.ball.acc_slide),
            ("ball.acc_roll", self.ball.acc_roll),
            ("ball.stop_speed", self.ball.stop_speed),
            ("ball.chip.gravity", self.ball.chip.gravity),
            ("pass.dt", self.pass.dt),
            ("view.rate_hz", self.view.rate_hz),
            ("view.record_hz", self.view.record_hz),
        ] {
            positive(k, v as f64);
        }
        let mut check = |ok: bool, key: &str, message: String| {
            if !ok {
                errors.push((key.to_string(), message));
            }
        };
        check(
            f.boundary_width >= 0.0,
            "field.boundary_width",
            format!("must be >= 0, is {}", f.boundary_width),
        );
        check(
            (1..=16).contains(&f.max_robots),
            "field.max_robots",
            format!("must be 1..=16, is {}", f.max_robots),
        );
        check(
            self.kick.flat_max_speed <= 6.5,
            "kick.flat_max_speed",
            format!(
                "the rules cap the ball at 6.5 m/s, is {}",
                self.kick.flat_max_speed
            ),
        );
        check(
            self.kick.min_speed <= self.kick.flat_max_speed
                && self.kick.min_speed <= self.kick.chip_max_speed,
            "kick.min_speed",
            "must not exceed the flat and chip limits".into(),
        );
        let e = self.kick.efficiency;
        check(
            e > 0.0 && e <= 1.0,
            "kick.efficiency",
            format!("must be in (0, 1], is {e}"),
        );
        let k = self.ball.k_switch;
        check(
            k > 0.0 && k <= 1.0,
            "ball.k_switch",
            format!("must be in (0, 1], is {k}"),
        );
        let c = &self.ball.chip;
        check(
            c.angle_deg > 0.0 && c.angle_deg < 90.0,
            "ball.chip.angle_deg",
            format!("must be in (0, 90), is {}", c.angle_deg),
        );
        for (key, v) in [
            ("ball.chip.damping_z", c.damping_z),
            ("ball.chip.damping_xy_first_hop", c.damping_xy_first_hop),
            ("ball.chip.damping_xy_other_hops", c.damping_xy_other_hops),
        ] {
            check(
                (0.0..1.0).contains(&v),
                key,
                format!("must be in [0, 1), is {v}"),
            );
        }
        check(
            c.min_hop_height > 0.0,
            "ball.chip.min_hop_height",
            format!("must be > 0, is {}", c.min_hop_height),
        );
        let p = &self.pass;
        check(
            !p.modes.is_empty(),
            "pass.modes",
            "needs at least one kick mode".into(),
        );
        check(
            (1..=1024).contains(&p.directions),
            "pass.directions",
            format!("must be 1..=1024, is {}", p.directions),
        );
        check(
            (1..=256).contains(&p.speeds),
            "pass.speeds",
            format!("must be 1..=256, is {}", p.speeds),
        );
        check(
            (1..=32).contains(&p.max_robots),
            "pass.max_robots",
            format!("must be 1..=32, is {}", p.max_robots),
        );
        for (key, v) in [
            ("pass.margin", p.margin),
            ("pass.edge_margin", p.edge_margin),
            ("pass.edge_margin_per_m", p.edge_margin_per_m),
            ("pass.progress_weight", p.progress_weight),
        ] {
            check(
                v >= 0.0 && v.is_finite(),
                key,
                format!("must be >= 0, is {v}"),
            );
        }
        let t = &self.tracker;
        for (key, v) in [
            ("tracker.max_clock_skew", t.max_clock_skew),
            ("tracker.robot_timeout", t.robot_timeout),
            ("tracker.ball_timeout", t.ball_timeout),
            ("tracker.max_measurement_delay", t.max_measurement_delay),
            ("tracker.robot_pos_noise", t.robot_pos_noise as f64),
            ("tracker.robot_angle_noise", t.robot_angle_noise as f64),
            ("tracker.robot_acc_noise", t.robot_acc_noise as f64),
            (
                "tracker.robot_angular_acc_noise",
                t.robot_angular_acc_noise as f64,
            ),
            ("tracker.ball_pos_noise", t.ball_pos_noise as f64),
            ("tracker.ball_acc_noise", t.ball_acc_noise as f64),
            (
                "tracker.ball_acc_noise_near_robot",
                t.ball_acc_noise_near_robot as f64,
            ),
            ("tracker.gate_sigmas", t.gate_sigmas as f64),
            ("tracker.robot_gate_min", t.robot_gate_min as f64),
            ("tracker.ball_gate_min", t.ball_gate_min as f64),
            ("tracker.kick_dv", t.kick_dv as f64),
            ("tracker.kick_robot_distance", t.kick_robot_distance as f64),
            ("tracker.kick_fit_tolerance", t.kick_fit_tolerance as f64),
            ("tracker.chip_min_height", t.chip_min_height as f64),
            (
                "game.ball_moved_distance",
                self.game.ball_moved_distance as f64,
            ),
            ("game.free_kick_time", self.game.free_kick_time),
            ("game.kickoff_time", self.game.kickoff_time),
            ("game.stop_max_speed", self.game.stop_max_speed as f64),
            (
                "game.stop_ball_distance",
                self.game.stop_ball_distance as f64,
            ),
            ("game.referee_timeout", self.game.referee_timeout),
            (
                "game.counter_regress_confirm",
                self.game.counter_regress_confirm,
            ),
        ] {
            check(
                v.is_finite() && v > 0.0,
                key,
                format!("must be a positive number, is {v}"),
            );
        }
        check(
            t.vision_latency.is_finite() && (0.0..1.0).contains(&t.vision_latency),
            "tracker.vision_latency",
            format!("must be in [0, 1) s, is {}", t.vision_latency),
        );
        check(
            t.field_margin >= 0.0,
            "tracker.field_margin",
            format!("must be >= 0, is {}", t.field_margin),
        );
        check(
            (0.0..=1.0).contains(&t.min_confidence),
            "tracker.min_confidence",
            format!("must be in [0, 1], is {}", t.min_confidence),
        );
        check(
            t.reinit_after >= 1,
            "tracker.reinit_after",
            "must be >= 1".into(),
        );
        check(
            (3..=20).contains(&t.kick_fit_samples),
            "tracker.kick_fit_samples",
            format!("must be 3..=20, is {}", t.kick_fit_samples),
        );
        errors.extend(self.sim.validate());
        self.score.validate(&mut errors);
        errors
    }
}

impl Config {
    /// The ball model of `[ball]` for the physics code.
    pub fn ball_params(&self) -> crate::physics::BallParams {
        let b = &self.ball;
        let c = &b.chip;
        crate::physics::BallParams {
            acc_slide: b.acc_slide,
            acc_roll: b.acc_roll,
            k_switch: b.k_switch,
            stop_speed: b.stop_speed,
            chip: crate::physics::ChipParams {
                angle_deg: c.angle_deg,
                damping_z: c.damping_z,
                damping_xy_first_hop: c.damping_xy_first_hop,
                damping_xy_other_hops: c.damping_xy_other_hops,
                min_hop_height: c.min_hop_height,
                gravity: c.gravity,
            },
        }
    }

    /// The kick command (m/s) that makes the ball leave at `ball_speed`: the models, the sweep
    /// and the skills all reason in ball speeds; the kicker loses `kick.efficiency`.
    pub fn kick_command_speed(&self, ball_speed: f32) -> f32 {
        ball_speed / self.kick.efficiency
    }

    /// Our robots' motion limits (`[robot]`).
    pub fn robot_limits(&self) -> crate::physics::RobotLimits {
        let r = &self.robot;
        crate::physics::RobotLimits {
            vel_max: r.vel_max,
            acc_max: r.acc_max,
            vel_max_w: r.vel_max_w,
            acc_max_w: r.acc_max_w,
            radius: r.radius,
        }
    }

    /// The motion limits we assume for opponents (`[opponent]`, rotation and size as ours).
    pub fn opponent_limits(&self) -> crate::physics::RobotLimits {
        crate::physics::RobotLimits {
            vel_max: self.opponent.vel_max,
            acc_max: self.opponent.acc_max,
            ..self.robot_limits()
        }
    }
}

impl fmt::Display for Config {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match toml::to_string_pretty(self) {
            Ok(s) => f.write_str(&s),
            Err(_) => write!(f, "{self:?}"),
        }
    }
}

/// Deep merge: tables merge key by key, anything else in `over` replaces what `base` had.
fn merge_tables(base: &mut toml::Table, over: toml::Table) {
    for (key, value) in over {
        match (base.get_mut(&key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge_tables(b, o),
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
}

/// Finds which layer set a dotted key last and on which line, for error messages.
fn locate_key(layers: &[Layer], key: &str) -> (String, Option<usize>) {
    let (section, leaf) = key.rsplit_once('.').unwrap_or(("", key));
    for layer in layers.iter().rev() {
        if let Some(line) = find_key_line(&layer.text, section, leaf) {
            return (layer.name.clone(), Some(line));
        }
    }
    (
        layers.last().map(|l| l.name.clone()).unwrap_or_default(),
        None,
    )
}

/// 1-based line of `leaf = …` inside `[section]` (plain tables only, which is what our files use).
fn find_key_line(text: &str, section: &str, leaf: &str) -> Option<usize> {
    let mut current = String::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if let Some(header) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            current = header.trim().to_string();
            continue;
        }
        if current == section {
            if let Some((k, _)) = line.split_once('=') {
                if k.trim() == leaf {
                    return Some(i + 1);
                }
            }
        }
    }
    None
}

/// Loads `files` over the defaults, or the defaults alone when none are given.
pub fn load_or_default(files: &[PathBuf]) -> Result<Config, ConfigError> {
    Config::load(files)
}

/// A path relative to the crate root (for tests and tools that ship files in the repo).
pub fn repo_path(rel: impl AsRef<Path>) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_toml_equals_rust_defaults() {
        let parsed: Config = toml::from_str(DEFAULT_TOML).expect("default.toml parses");
        assert_eq!(parsed, Config::default());
        assert_eq!(Config::builtin().unwrap(), Config::default());
    }

    /// Every key of the config appears in default.toml with a comment right above it (or above
    /// the run of keys it belongs to).
    #[test]
    fn every_key_is_in_default_toml_and_documented() {
        let defaults = toml::Value::try_from(Config::default()).unwrap();
        let defaults = defaults.as_table().unwrap();
        let text_table: toml::Table = toml::from_str(DEFAULT_TOML).unwrap();
        fn keys(t: &toml::Table, prefix: &str, out: &mut Vec<String>) {
            for (k, v) in t {
                let full = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                match v {
                    toml::Value::Table(sub) => keys(sub, &full, out),
                    _ => out.push(full),
                }
            }
        }
        let (mut a, mut b) = (Vec::new(), Vec::new());
        keys(defaults, "", &mut a);
        keys(&text_table, "", &mut b);
        a.sort();
        b.sort();
        assert_eq!(a, b, "default.toml must list exactly the config's keys");
        // Documented: the nearest non-blank line above each key line is a comment or a key
        // (a run of related keys shares one comment), and every run starts with a comment.
        let lines: Vec<&str> = DEFAULT_TOML.lines().map(str::trim).collect();
        for (i, line) in lines.iter().enumerate() {
            let is_key = !line.starts_with('#') && !line.starts_with('[') && line.contains('=');
            if !is_key {
                continue;
            }
            let mut j = i;
            loop {
                assert!(j > 0, "key on line {} has no comment", i + 1);
                j -= 1;
                let above = lines[j];
                if above.starts_with('#') {
                    break;
                }
                assert!(
                    !above.is_empty() && !above.starts_with('['),
                    "key `{line}` (line {}) has no comment above it",
                    i + 1
                );
            }
        }
    }

    #[test]
    fn a_layer_changes_only_its_keys() {
        let c = Config::from_toml_str("test.toml", "[network]\nvision_port = 10020\n").unwrap();
        assert_eq!(c.network.vision_port, 10020);
        assert_eq!(c.network.referee_port, 10003);
        assert_eq!(c.robot, RobotConfig::default());
    }

    #[test]
    fn shipped_profiles_load() {
        for name in [
            "config/grsim.toml",
            "config/field.toml",
            "config/default.toml",
        ] {
            Config::load(&[repo_path(name)]).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        let g = Config::load(&[repo_path("config/grsim.toml")]).unwrap();
        assert_eq!(g.network.vision_port, 10020);
        assert_eq!(g.radio.backend, RadioBackend::Grsim);
    }

    #[test]
    fn unknown_key_names_file_key_and_line() {
        let err = Config::from_toml_str("mine.toml", "[robot]\nvel_max = 2.0\nvel_maxx = 3.0\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("mine.toml"), "{err}");
        assert!(err.contains("vel_maxx"), "{err}");
        assert!(err.contains("line 3"), "{err}");
    }

    #[test]
    fn wrong_type_names_file_key_and_line() {
        let err = Config::from_toml_str("mine.toml", "\n[network]\nvision_port = \"ten\"\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("mine.toml") && err.contains("vision_port"),
            "{err}"
        );
        assert!(err.contains("line 3"), "{err}");
    }

    #[test]
    fn out_of_range_names_file_key_and_line() {
        let err = Config::from_toml_str("mine.toml", "[kick]\n\nflat_max_speed = 9.0\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("mine.toml"), "{err}");
        assert!(err.contains("kick.flat_max_speed"), "{err}");
        assert!(err.contains("line 3"), "{err}");
        let err = Config::from_toml_str("x.toml", "[ball.chip]\ndamping_z = 1.5\n").unwrap_err();
        assert!(err.to_string().contains("ball.chip.damping_z"), "{err}");
    }

    #[test]
    fn missing_file_is_a_clear_error() {
        let err = Config::load(&[PathBuf::from("/nonexistent/x.toml")]).unwrap_err();
        assert!(err.to_string().contains("/nonexistent/x.toml"));
    }
}
