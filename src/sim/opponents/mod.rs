//! Sparring teams for the embedded simulator (`--blue/--yellow NAME`), stronger than the
//! baseline, each built on the same skills as our team (`ai::skills`, `ai::motion`). Outside of
//! open play (HALT, STOP, kickoffs, the other side's set pieces) they obey the referee like the
//! baseline does; the game controller counts their fouls too. Deterministic per seed.
//!
//! - `press` ([`press`]): chases the ball holder with two robots, marks the likeliest receivers
//!   man to man, a wall of three in front of its defense area, the keeper on the line; shoots
//!   hard from up to 6 m and clears long under pressure. The style that beat us in grSim.
//! - `idle` ([`idle`]): sends nothing; its robots stand where they are.

pub mod idle;
pub mod press;
