//! The team: roles, plays and referee compliance on top of the skills.
//!
//! `Team::tick(&World, &Situation) -> Commands` is a plain function of its inputs and the
//! team's own memory (roles last frame, the pass in flight, who may not touch the ball): the
//! live loop, the embedded simulator, the trainer and the tests all drive the same code.
//!
//! This file holds the team's memory and the tick that orders the decisions; each decision
//! has its own file: `leader` (who plays the ball and what it does with it), `positions`
//! (the spots of the field players), `goalie`, `placement` (ball placement) and `rules`
//! (obstacles, the rule guard, and what a stoppage asks of every robot).

pub mod attack;
pub mod context;
pub mod guard;
pub mod motion;
pub mod roles;
pub mod sim_team;
pub mod skills;
pub mod sweep_planner;
pub mod threats;
pub mod view;

mod goalie;
mod leader;
mod placement;
mod positions;
pub mod route;
mod rules;
mod support;

use crate::command::{Commands, Kick};
use crate::config::Config;
use crate::geometry::{Field, Vec2};
use crate::pass::pipeline::Delivery;
use crate::world::{Robot, World};
use attack::{Decision, PassPlanner};
use motion::MoveLimits;
use roles::RoleAssigner;
use rules::escape_ball_circle;
use skills::SkillContext;

/// What the rules allow now, from our point of view (built from the referee state).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Situation {
    /// No robot may move.
    Halt,
    /// Robots slower than 1.5 m/s and 0.5 m away from the ball.
    Stop,
    /// A team is in timeout: stand still.
    Timeout,
    KickoffPrepare {
        ours: bool,
    },
    /// NORMAL_START after a kickoff preparation, before the ball moved.
    Kickoff {
        ours: bool,
    },
    PenaltyPrepare {
        ours: bool,
    },
    Penalty {
        ours: bool,
    },
    /// A free kick, before the ball moved.
    FreeKick {
        ours: bool,
    },
    /// Ball placement to `target` (normalized frame).
    Placement {
        ours: bool,
        target: Vec2,
    },
    /// The ball is in play.
    Running,
}

/// The situation plus the referee facts every play needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Context {
    pub situation: Situation,
    /// Our goalkeeper's id (the referee's `TeamInfo.goalkeeper`).
    pub goalie: u32,
    /// How many robots we may have on the field (cards).
    pub max_robots: usize,
}

/// Safety margins on top of the rules' numbers.
const STOP_SPEED: f32 = 1.2;
const STOP_DISTANCE: f32 = 0.5 + 0.2;
const DEFENSE_CLEARANCE: f32 = 0.09 + 0.12;
/// The centre of a leader lining up by our defense area may stand this far (m) plus the
/// planner's clearance (0.12) off the area: 0.15 m, beyond the rule guard's 0.11 m.
const LEADER_AREA_CLEARANCE: f32 = 0.03;
/// In our set pieces the robots that do not kick keep this far from the ball (centre).
const SET_PIECE_BALL_CLEARANCE: f32 = 0.4;
/// Our free kicks with the ball this close to our defense area are the keeper's.
const KEEPER_KICK_REACH: f32 = 0.45;
/// The kicker of a set piece keeps this far from the ball until another robot touched it.
const NO_TOUCH_BALL_CLEARANCE: f32 = 0.3;
/// Another robot's centre this close (m) to the ball has touched it, which lifts our
/// set-piece kicker's double-touch ban: contact with a robot's round side (0.09 + the ball's
/// 0.0215) and 15 mm for vision. A stricter 5 mm (below our referee's 12 mm) cost goals at
/// home (seeds 1..40 against the baseline 115 : 0 against 127 : 0): a kicker kept off a ball
/// that a side touch had freed. In grSim a teammate 0.13 m from the ball of our corner did not
/// count, yet the kicker's next touch was a double touch there (a lead).
const OTHER_TOUCH_WITHIN: f32 = 0.09 + skills::BALL_RADIUS + 0.015;
/// What the rule guard enforces, centre distances: the ball's 0.5 m with the body outside it
/// too, our defense area with the whole body outside, theirs untouched.
const GUARD_BALL_DISTANCE: f32 = 0.5 + 0.09;
const GUARD_OWN_AREA_MARGIN: f32 = 0.09 + 0.02;
const GUARD_THEIR_AREA_MARGIN: f32 = 0.09 + 0.03;
/// Closest (m, centre to centre) a marker's spot may be to its man: two radii and room to
/// turn, so that marking never becomes pushing.
const MARKER_MIN_GAP: f32 = 0.3;

/// The two defenders stand this far (m) either side of the line from our goal to the ball,
/// along the defense area's edge: shoulder to shoulder (robot diameter 0.18 m), so a shot
/// cannot pass between them. At 0.2 they left a 0.22 m gap, and in grSim a 5.9 m/s shot from
/// beside the area's corner went through it.
const DEFENDER_OFFSET: f32 = 0.1;

/// Ball speed (m/s) along the planned pass's direction at which the pass counts as kicked
/// (less for slower passes: 0.6 of the pass's speed).
const PASS_SEEN_SPEED: f32 = 0.8;

/// The pass the team is playing: the kicker's aim and the receiver's target.
#[derive(Clone, Copy, Debug)]
struct PassPlan {
    kicker: u32,
    receiver: u32,
    point: Vec2,
    dir: Vec2,
    kick: Kick,
    /// When the plan was made (s, world time); plans expire.
    since: f64,
    kicked: bool,
}

/// Our team's AI.
pub struct Team {
    config: std::sync::Arc<Config>,
    assigner: RoleAssigner,
    planner: Box<dyn PassPlanner + Send>,
    pass: Option<PassPlan>,
    /// Who kicked a set piece and may not touch the ball again before another robot has.
    no_touch: Option<u32>,
    last_situation: Option<Situation>,
    /// Ball position when the current set piece started (to notice it moved).
    set_piece_ball: Option<Vec2>,
    /// The leader's last shot or clearance (leader, decision, since), kept briefly so the robot
    /// can line up instead of chasing an aim point that moves every frame.
    held: Option<(u32, Decision, f64)>,
    /// The leader's turned kick away from a body at the ball (leader, direction, chip speed,
    /// since; see `Team::escape_body_at_ball`), kept while the leader turns to it.
    escape: Option<(u32, Vec2, f32, f64)>,
    /// The leader taking the ball on its dribbler to turn with it (leader, since).
    taking: Option<(u32, f64)>,
    /// The robot taking our set piece, once chosen (see `Team::pick_leader`).
    set_piece_kicker: Option<u32>,
    /// What each robot did last tick: (id, role, target), for tests and tracing.
    pub roles: Vec<(u32, String, Vec2)>,
    /// `TIKITAKA_TRACE_ROBOT=id[,id…]` (or `all`) prints those robots' roles, targets and
    /// commands every tick, to stderr.
    trace_robot: Option<TraceRobots>,
    /// The referee's designated position (normalized frame) while one is announced: during a
    /// STOP before a free kick the ball will be placed there (by a team or by hand).
    designated: Option<Vec2>,
    /// The placer that has the ball on its dribbler (see [`Team::place_ball`]).
    place_holding: Option<u32>,
    /// The opponents' likely receivers (their sweep), for the markers.
    threats: threats::Threats,
    threat_ids: Vec<u32>,
    /// Each supporter slot's point last frame (`support::open_spots` keeps it unless another
    /// is clearly more open).
    support_last: std::collections::HashMap<String, Vec2>,
    /// What the last tick did, for the viewer.
    shown: view::Shown,
}

impl Team {
    /// The team for the embedded simulator and tools: the sweep runs in the tick and its
    /// result is used a tick later (what the live worker gives on an idle machine), so matches
    /// stay deterministic per seed.
    pub fn new(config: &Config) -> Self {
        Self::with_scorer(config, Self::configured_scorer(config), Delivery::NextTick)
    }

    /// The team for the live `run`: the sweep on a worker thread when `pass.sweep_worker`
    /// (the tick never waits for it), else as in [`Team::new`].
    pub fn live(config: &Config) -> Self {
        let delivery = if config.pass.sweep_worker {
            Delivery::Worker
        } else {
            Delivery::NextTick
        };
        Self::with_scorer(config, Self::configured_scorer(config), delivery)
    }

    /// Blocks until the pass search under way has finished. Only for benchmarks, which stand for
    /// the idle time between two frames with it; a tick never waits.
    pub fn wait_for_sweep(&mut self) {
        self.planner.wait();
    }

    /// The scorer named in `[score]` (the learned MLP by default); the team's own linear
    /// scorer (`None`) when that cannot be loaded.
    fn configured_scorer(config: &Config) -> Option<Box<dyn sweep_planner::CacopScorer + Send>> {
        match crate::score::from_config(config) {
            Ok(s) => Some(Box::new(crate::score::team::ScorerAdapter(s))),
            Err(e) => {
                tracing::warn!("[score] scorer unavailable ({e}); using the team's linear scorer");
                None
            }
        }
    }

    fn with_scorer(
        config: &Config,
        scorer: Option<Box<dyn sweep_planner::CacopScorer + Send>>,
        delivery: Delivery,
    ) -> Self {
        let planner = sweep_planner::SweepPassPlanner::new(config, scorer, delivery);
        Self::with_planner(config, Box::new(planner))
    }

    /// With a given pass planner (the feasible-set sweep is the default; `attack::LinePassPlanner`
    /// is the simple line check).
    pub fn with_planner(config: &Config, planner: Box<dyn PassPlanner + Send>) -> Self {
        Self {
            config: std::sync::Arc::new(config.clone()),
            assigner: RoleAssigner::new(0.4),
            planner,
            pass: None,
            no_touch: None,
            last_situation: None,
            set_piece_ball: None,
            held: None,
            escape: None,
            taking: None,
            set_piece_kicker: None,
            roles: Vec::new(),
            trace_robot: std::env::var("TIKITAKA_TRACE_ROBOT")
                .ok()
                .and_then(|v| TraceRobots::parse(&v)),
            designated: None,
            place_holding: None,
            threats: threats::Threats::new(config),
            threat_ids: Vec::new(),
            support_last: std::collections::HashMap::new(),
            shown: view::Shown::default(),
        }
    }

    /// The referee's designated position (`Game::designated_position`, normalized frame), set
    /// before each `tick`: in a STOP it says where the ball will be put for the free kick, and
    /// the robots keep clear of it and of the way there as well.
    pub fn set_designated(&mut self, p: Option<Vec2>) {
        self.designated = p;
    }

    fn skill_context<'a>(
        c: &'a Config,
        field: &'a Field,
        situation: Situation,
    ) -> SkillContext<'a> {
        let vel_max = match situation {
            Situation::Stop | Situation::Placement { .. } => STOP_SPEED.min(c.robot.vel_max),
            _ => c.robot.vel_max,
        };
        SkillContext {
            config: c,
            field,
            ball_params: c.ball_params(),
            limits: MoveLimits {
                vel_max,
                acc_max: c.robot.acc_max,
                clearance: c.robot.radius + 0.03,
                period: 1.0 / c.radio.rate_hz as f32,
            },
            period: 1.0 / c.radio.rate_hz as f32,
        }
    }

    /// One decision for every robot of ours.
    pub fn tick(&mut self, world: &World, ctx: &Context) -> Commands {
        let commands = self.decide_all(world, ctx);
        self.shown.situation = format!("{:?}", ctx.situation);
        self.shown.record_commands(world, &commands.robots);
        commands
    }

    fn decide_all(&mut self, world: &World, ctx: &Context) -> Commands {
        self.roles.clear();
        self.shown.decision = None;
        if matches!(ctx.situation, Situation::Halt | Situation::Timeout) {
            self.pass = None;
            return Commands::stop_all(world.ours.iter().map(|r| r.id));
        }
        if self.last_situation != Some(ctx.situation) {
            // Our set piece just became play: the robot at the spot touched the ball last.
            let ours_set_piece = matches!(
                self.last_situation,
                Some(
                    Situation::Kickoff { ours: true }
                        | Situation::FreeKick { ours: true }
                        | Situation::Penalty { ours: true }
                )
            );
            if ours_set_piece
                && ctx.situation == Situation::Running
                && self.no_touch.is_none()
                && let Some(spot) = self.set_piece_ball
                && let Some(kicker) = world
                    .ours
                    .iter()
                    .filter(|r| (r.pos - spot).norm() < 0.35)
                    .min_by(|a, b| (a.pos - spot).norm().total_cmp(&(b.pos - spot).norm()))
            {
                self.no_touch = Some(kicker.id);
            }
            if matches!(ctx.situation, Situation::Stop | Situation::Halt) {
                self.pass = None;
                // A stoppage ends any double-touch ban: the next set piece has its own kicker
                // (a ban left over kept the next kicker from being banned at all).
                self.no_touch = None;
            }
            if !matches!(ctx.situation, Situation::Running) {
                self.set_piece_ball = world.ball.map(|b| b.pos);
            }
            self.last_situation = Some(ctx.situation);
        }
        self.update_no_touch(world);
        self.observe_kick(world);
        let field = world.field;
        let config = self.config.clone();
        let skill = Self::skill_context(&config, &field, ctx.situation);
        let goalie_id = world
            .ours
            .iter()
            .find(|r| r.id == ctx.goalie)
            .map(|r| r.id)
            .or_else(|| world.ours.first().map(|r| r.id));
        // Cards: the robots beyond what we may field park at the side (highest ids first).
        let mut field_robots: Vec<&Robot> = world
            .ours
            .iter()
            .filter(|r| Some(r.id) != goalie_id)
            .collect();
        let allowed_field = ctx
            .max_robots
            .saturating_sub(usize::from(goalie_id.is_some()));
        let mut parked: Vec<&Robot> = Vec::new();
        while field_robots.len() > allowed_field {
            if let Some(r) = field_robots.pop() {
                parked.push(r);
            }
        }
        let mut out = Vec::with_capacity(world.ours.len());
        for (i, r) in parked.iter().enumerate() {
            let spot = Vec2::new(-0.3 - 0.3 * i as f32, -field.half_width - 0.15);
            let obs = self.obstacles(world, r.id, ctx, false);
            out.push(skills::go_to(&skill, r, spot, 0.0, &obs, &skill.limits));
        }
        // Our free kick next to our own defense area: a field robot could not get behind the
        // ball without entering the area, so the keeper takes it.
        let keeper_kicks = matches!(ctx.situation, Situation::FreeKick { ours: true })
            && goalie_id.is_some()
            && self.no_touch.is_none_or(|id| Some(id) != goalie_id)
            && world
                .ball
                .is_some_and(|b| field.in_our_defense_area(b.pos, KEEPER_KICK_REACH));
        if let Some(g) = goalie_id.and_then(|id| world.our_robot(id)) {
            if keeper_kicks && let Some(ball) = world.ball {
                self.roles.push((g.id, "leader".into(), ball.pos));
                let cmd = self.lead(world, g, ctx, &skill, &ball, true);
                out.push(cmd);
            } else {
                self.roles.push((g.id, "keeper".into(), g.pos));
                out.push(self.goalie(world, g, ctx, &skill));
            }
        }
        self.threat_ids = if matches!(ctx.situation, Situation::Running) {
            self.threats.update(world).to_vec()
        } else {
            Vec::new()
        };
        out.extend(self.field_players(world, &field_robots, ctx, &skill, keeper_kicks));
        if matches!(
            ctx.situation,
            Situation::Stop | Situation::FreeKick { ours: false }
        ) && let Some(ball) = world.ball
        {
            escape_ball_circle(world, ball.pos, goalie_id, &skill, &mut out);
        }
        self.guard(world, ctx, goalie_id, &skill, &mut out);
        if let Some(which) = &self.trace_robot {
            for robot in world.ours.iter().filter(|r| which.wants(r.id)) {
                let id = robot.id;
                let role = self.roles.iter().find(|r| r.0 == id);
                let cmd = out.iter().find(|c| c.id == id);
                eprintln!(
                    "trace t={:.2} {:?} robot {id} at {:?} role {:?} cmd {:?} ball {:?}",
                    world.time,
                    ctx.situation,
                    (robot.pos.x, robot.pos.y, robot.orientation),
                    role.map(|r| (&r.1, r.2.x, r.2.y)),
                    cmd.map(|c| (c.vel.x, c.vel.y, c.kick.is_some(), c.dribbler)),
                    world.ball.map(|b| (b.pos.x, b.pos.y, b.vel.x, b.vel.y))
                );
            }
        }
        Commands { robots: out }
    }

    /// Marks the planned pass as kicked once the ball is seen leaving along its direction:
    /// only then does the receiver play it and the kicker let it go.
    fn observe_kick(&mut self, world: &World) {
        let (Some(plan), Some(ball)) = (self.pass.as_mut(), world.ball) else {
            return;
        };
        let speed = ball.vel.norm();
        let seen = (0.6 * plan.kick.speed).clamp(0.3, PASS_SEEN_SPEED);
        if !plan.kicked && speed > seen && ball.vel.dot(&plan.dir) > 0.85 * speed {
            plan.kicked = true;
            plan.since = world.time;
        }
    }

    /// Clears the double-touch ban once another robot has touched the ball.
    fn update_no_touch(&mut self, world: &World) {
        let (Some(kicker), Some(ball)) = (self.no_touch, world.ball) else {
            return;
        };
        let touched_by_other = world
            .ours
            .iter()
            .chain(&world.theirs)
            .filter(|r| {
                r.id != kicker || world.theirs.iter().any(|t| t.id == r.id && t.pos == r.pos)
            })
            .any(|r| (r.pos - ball.pos).norm() < OTHER_TOUCH_WITHIN);
        if touched_by_other {
            self.no_touch = None;
        }
    }
}

/// Which robots `TIKITAKA_TRACE_ROBOT` traces.
#[derive(Clone, Debug, PartialEq)]
enum TraceRobots {
    All,
    Ids(Vec<u32>),
}

impl TraceRobots {
    /// `all`, or ids separated by commas; `None` for anything else.
    fn parse(text: &str) -> Option<Self> {
        if text.trim() == "all" {
            return Some(Self::All);
        }
        let ids: Option<Vec<u32>> = text.split(',').map(|t| t.trim().parse().ok()).collect();
        ids.filter(|v| !v.is_empty()).map(Self::Ids)
    }

    fn wants(&self, id: u32) -> bool {
        match self {
            Self::All => true,
            Self::Ids(ids) => ids.contains(&id),
        }
    }
}

/// The kick that a `Decision::Pass` carries.
pub use attack::PassKick;

#[cfg(test)]
mod tests;
