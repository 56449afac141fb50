//! Physics models shared by the tracker, the pass sweep, the skills and the simulator.
//!
//! * [`ball`]: the two-phase straight ball (slide, then roll) and the chip ball with fixed-loss hops.
//! * [`bangbang`]: time-optimal bang-bang robot motion, 1D and 2D (Purwin & D'Andrea α split).
//! * [`intercept`]: the paper's first-interception definition on a sampled ball path.
//!
//! Everything is `f32`, SI units (m, s, rad) and closed form, because the WGSL sweep shader mirrors
//! these formulas and a test holds it to this code.

pub mod ball;
pub mod bangbang;
pub mod intercept;

/// The 2D vector type of the physics models (metres, metres per second, ...).
pub type Vec2 = nalgebra::Vector2<f32>;

pub use ball::{BallParams, ChipBall, ChipParams, Hop, StraightBall};
pub use bangbang::{
    RobotLimits, Traj1d, Traj2d, has_idle_axis, lower_bound_speed, proving_split_time, time_1d,
    time_2d, time_2d_at_most, time_2d_bounds, time_2d_decide, time_2d_lower_bound,
    time_2d_lower_bound_capped, time_2d_split, time_2d_within, time_rotation,
};
pub use intercept::{
    BallSample, FieldBounds, Interception, ceil_u32, intercept, rest_step, sample_chip,
    sample_straight,
};
