//! The team: roles, plays and referee compliance on top of the skills.
//!
//! `Team::tick(&World, &Situation) -> Commands` is a plain function of its inputs and the
//! team's own memory (roles last frame, the pass in flight, who may not touch the ball): the
//! live loop, the embedded simulator, the trainer and the tests all drive the same code.

pub mod attack;
pub mod context;
pub mod guard;
pub mod motion;
pub mod roles;
pub mod sim_team;
pub mod skills;
pub mod sweep_planner;
pub mod threats;

use crate::command::{Commands, Kick, RobotCommand};
use crate::config::{Config, KickMode};
use crate::geometry::{Field, Vec2};
use crate::pass::pipeline::Delivery;
use crate::physics::StraightBall;
use crate::world::{Ball, Robot, World};
use attack::{Decision, PassPlanner};
use motion::{MoveLimits, Obstacle};
use roles::{RoleAssigner, Slot};
use skills::{SkillContext, angle_of};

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
/// In our set pieces the robots that do not kick keep this far from the ball (centre).
const SET_PIECE_BALL_CLEARANCE: f32 = 0.4;
/// Our free kicks with the ball this close to our defense area are the keeper's.
const KEEPER_KICK_REACH: f32 = 0.45;
/// The kicker of a set piece keeps this far from the ball until another robot touched it.
const NO_TOUCH_BALL_CLEARANCE: f32 = 0.3;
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
    /// What each robot did last tick: (id, role, target), for tests and tracing.
    pub roles: Vec<(u32, String, Vec2)>,
    /// `TIKITAKA_TRACE_ROBOT=id` prints that robot's role, target and command every tick.
    trace_robot: Option<u32>,
    /// The referee's designated position (normalized frame) while one is announced: during a
    /// STOP before a free kick the ball will be placed there (by a team or by hand).
    designated: Option<Vec2>,
    /// The placer that has the ball on its dribbler (see [`Team::place_ball`]).
    place_holding: Option<u32>,
    /// The opponents' likely receivers (their sweep), for the markers.
    threats: threats::Threats,
    threat_ids: Vec<u32>,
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
            roles: Vec::new(),
            trace_robot: std::env::var("TIKITAKA_TRACE_ROBOT")
                .ok()
                .and_then(|v| v.parse().ok()),
            designated: None,
            place_holding: None,
            threats: threats::Threats::new(config),
            threat_ids: Vec::new(),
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
        self.roles.clear();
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
        if let Some(id) = self.trace_robot {
            let robot = world.our_robot(id);
            let role = self.roles.iter().find(|r| r.0 == id);
            let cmd = out.iter().find(|c| c.id == id);
            eprintln!(
                "trace t={:.2} {:?} robot {id} at {:?} role {:?} cmd {:?}",
                world.time,
                ctx.situation,
                robot.map(|r| (r.pos.x, r.pos.y)),
                role.map(|r| (&r.1, r.2.x, r.2.y)),
                cmd.map(|c| (c.vel.x, c.vel.y, c.kick.is_some()))
            );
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
            .any(|r| (r.pos - ball.pos).norm() < 0.09 + skills::BALL_RADIUS + 0.015);
        if touched_by_other {
            self.no_touch = None;
        }
    }

    /// The obstacles robot `id` must avoid in this situation.
    fn obstacles(&self, world: &World, id: u32, ctx: &Context, is_goalie: bool) -> Vec<Obstacle> {
        let f = &world.field;
        let mut obs: Vec<Obstacle> = world
            .ours
            .iter()
            .filter(|r| r.id != id)
            .chain(world.theirs.iter())
            .map(|r| Obstacle::Circle {
                center: r.pos + r.vel * 0.1,
                radius: 0.18,
            })
            .collect();
        let their_area = Obstacle::Rect {
            min: Vec2::new(
                f.half_length - f.defense_depth - DEFENSE_CLEARANCE,
                -f.defense_width / 2.0 - DEFENSE_CLEARANCE,
            ),
            max: Vec2::new(
                f.half_length + 1.0,
                f.defense_width / 2.0 + DEFENSE_CLEARANCE,
            ),
        };
        obs.push(their_area);
        if !is_goalie {
            obs.push(Obstacle::Rect {
                min: Vec2::new(
                    -f.half_length - 1.0,
                    -f.defense_width / 2.0 - DEFENSE_CLEARANCE,
                ),
                max: Vec2::new(
                    -f.half_length + f.defense_depth + DEFENSE_CLEARANCE,
                    f.defense_width / 2.0 + DEFENSE_CLEARANCE,
                ),
            });
        }
        if let Some(ball) = world.ball {
            match ctx.situation {
                Situation::Stop if self.designated.is_some() => {
                    let target = self.designated.unwrap_or(ball.pos);
                    obs.push(Obstacle::Capsule {
                        a: ball.pos,
                        b: target,
                        radius: STOP_DISTANCE - 0.09,
                    });
                }
                Situation::Stop
                | Situation::KickoffPrepare { ours: false }
                | Situation::Kickoff { ours: false }
                | Situation::FreeKick { ours: false }
                | Situation::PenaltyPrepare { .. }
                | Situation::Penalty { .. } => {
                    obs.push(Obstacle::Circle {
                        center: ball.pos,
                        radius: STOP_DISTANCE - 0.09,
                    });
                    // A ball still rolling (STOP right after a kick): out of its way too.
                    if ball.vel.norm() > 0.5 {
                        obs.push(Obstacle::Capsule {
                            a: ball.pos,
                            b: ball.pos + ball.vel * 1.5,
                            radius: STOP_DISTANCE - 0.09,
                        });
                    }
                }
                Situation::Placement {
                    ours: false,
                    target,
                } => {
                    obs.push(Obstacle::Capsule {
                        a: ball.pos,
                        b: target,
                        radius: STOP_DISTANCE - 0.09,
                    });
                }
                // The kicker of our last set piece may not touch the ball again before
                // another robot has.
                Situation::Running if self.no_touch == Some(id) => {
                    obs.push(Obstacle::Circle {
                        center: ball.pos,
                        radius: NO_TOUCH_BALL_CLEARANCE,
                    });
                }
                // Our set piece: only the kicker goes to the ball (a teammate's touch would
                // make it the kicker, and its next touch a double touch).
                Situation::KickoffPrepare { ours: true }
                | Situation::Kickoff { ours: true }
                | Situation::FreeKick { ours: true }
                | Situation::Placement { ours: true, .. }
                    if !self.roles.iter().any(|r| r.0 == id && r.1 == "leader") =>
                {
                    obs.push(Obstacle::Circle {
                        center: ball.pos,
                        radius: SET_PIECE_BALL_CLEARANCE,
                    });
                }
                _ => {}
            }
        }
        obs
    }

    /// The rule guard over every command (see `guard`): the ball's circle in STOP and in their
    /// set pieces (and the way to the designated position), the defense areas always, the ball
    /// for everyone but the kicker in our set pieces.
    fn guard(
        &self,
        world: &World,
        ctx: &Context,
        goalie: Option<u32>,
        skill: &SkillContext,
        out: &mut [RobotCommand],
    ) {
        let f = &world.field;
        let leader = self.roles.iter().find(|r| r.1 == "leader").map(|r| r.0);
        let placing = matches!(ctx.situation, Situation::Placement { ours: true, .. });
        let ball = world.ball;
        let ball_zone = |radius: f32| {
            ball.map(|b| guard::Zone::Circle {
                center: b.pos,
                radius,
                vel: b.vel,
            })
        };
        let keep = GUARD_BALL_DISTANCE;
        let mut common: Vec<guard::Zone> = Vec::new();
        let mut non_leader: Vec<guard::Zone> = Vec::new();
        match ctx.situation {
            Situation::Stop
            | Situation::FreeKick { ours: false }
            | Situation::KickoffPrepare { ours: false }
            | Situation::Kickoff { ours: false } => {
                common.extend(ball_zone(keep));
                // Where the ball will be put (the planner keeps clear of the whole way there;
                // the guard only of the spot, so that a robot may still cross that way).
                if ctx.situation == Situation::Stop
                    && let Some(t) = self.designated
                {
                    common.push(guard::Zone::Circle {
                        center: t,
                        radius: keep,
                        vel: Vec2::zeros(),
                    });
                }
            }
            Situation::Placement {
                ours: false,
                target,
            } => {
                if let Some(b) = ball {
                    common.push(guard::Zone::Capsule {
                        a: b.pos,
                        b: target,
                        radius: keep,
                    });
                }
            }
            Situation::KickoffPrepare { ours: true }
            | Situation::Kickoff { ours: true }
            | Situation::FreeKick { ours: true }
            | Situation::Placement { ours: true, .. } => {
                non_leader.extend(ball_zone(SET_PIECE_BALL_CLEARANCE - 0.1));
            }
            _ => {}
        }
        let banned = ball
            .filter(|_| ctx.situation == Situation::Running)
            .and(self.no_touch)
            .zip(ball_zone(NO_TOUCH_BALL_CLEARANCE - 0.1));
        let ours_area = guard::defense_zone(f, true, GUARD_OWN_AREA_MARGIN);
        let their_area = guard::defense_zone(f, false, GUARD_THEIR_AREA_MARGIN);
        let delay = skill.period.max(skill.config.robot.reaction_time);
        guard::apply(out, &world.ours, delay, skill.limits.vel_max, |id| {
            let is_leader = Some(id) == leader;
            let mut z = common.clone();
            if !is_leader {
                z.extend(non_leader.iter().copied());
            }
            // The set-piece kicker under the double-touch ban keeps off the ball.
            if let Some((kicker, zone)) = banned
                && kicker == id
            {
                z.push(zone);
            }
            if !(placing && is_leader) {
                if Some(id) != goalie {
                    z.push(ours_area);
                }
                z.push(their_area);
            }
            z
        });
    }

    fn goalie(
        &mut self,
        world: &World,
        g: &Robot,
        ctx: &Context,
        skill: &SkillContext,
    ) -> RobotCommand {
        let obs: Vec<Obstacle> = self
            .obstacles(world, g.id, ctx, true)
            .into_iter()
            .filter(|o| {
                !matches!(o, Obstacle::Circle { .. }) || matches!(ctx.situation, Situation::Stop)
            })
            .collect();
        let ball = world.ball.as_ref();
        match ctx.situation {
            // Only in play may the keeper go for the ball.
            Situation::Running => skills::goalie(skill, g, ball, &obs, &skill.limits),
            Situation::PenaltyPrepare { ours: false } | Situation::Penalty { ours: false } => {
                // On the goal line until the kick.
                let y = ball.map_or(0.0, |b| (b.pos.y * 0.2).clamp(-0.3, 0.3));
                let target = Vec2::new(-world.field.half_length + 0.09, y);
                let mut cmd = skills::go_to(skill, g, target, 0.0, &[], &skill.limits);
                if matches!(ctx.situation, Situation::Penalty { .. })
                    && let Some(b) = ball
                    && b.vel.x < -0.3
                {
                    cmd = skills::goalie(skill, g, ball, &[], &skill.limits);
                }
                cmd
            }
            _ => {
                // Stay home, on the line to the ball, without touching it.
                let mut cmd = skills::goalie(skill, g, None, &obs, &skill.limits);
                if let Some(b) = ball {
                    // The spot the keeper takes in play: from a corner it stands by the near
                    // post (a free kick played along the goal line goes in there).
                    let mut target = skills::keeper_spot(skill, b.pos);
                    if matches!(
                        ctx.situation,
                        Situation::Stop | Situation::FreeKick { ours: false }
                    ) {
                        target = keeper_clear_of_ball(&world.field, target, b.pos);
                    }
                    cmd = skills::go_to(
                        skill,
                        g,
                        target,
                        angle_of(b.pos - g.pos),
                        &obs,
                        &skill.limits,
                    );
                }
                cmd
            }
        }
    }

    fn field_players(
        &mut self,
        world: &World,
        robots: &[&Robot],
        ctx: &Context,
        skill: &SkillContext,
        keeper_kicks: bool,
    ) -> Vec<RobotCommand> {
        if robots.is_empty() {
            return Vec::new();
        }
        let f = world.field;
        let ball = world.ball;
        let ball_pos = ball.map_or(Vec2::zeros(), |b| b.pos);
        // Who plays the ball in this situation (if anyone may).
        let active = match ctx.situation {
            Situation::Running
            | Situation::Kickoff { ours: true }
            | Situation::KickoffPrepare { ours: true }
            | Situation::FreeKick { ours: true }
            | Situation::PenaltyPrepare { ours: true }
            | Situation::Penalty { ours: true }
            | Situation::Placement { ours: true, .. } => ball.is_some() && !keeper_kicks,
            _ => false,
        };
        let mut commands = Vec::with_capacity(robots.len());
        let mut rest: Vec<&Robot> = robots.to_vec();
        if active && let Some(ball) = ball {
            let leader = self.pick_leader(world, &rest, ctx, skill, &ball);
            if let Some(leader) = leader {
                rest.retain(|r| r.id != leader.id);
                let receiver = self
                    .pass
                    .filter(|p| p.kicker == leader.id || p.kicked)
                    .map(|p| p.receiver);
                self.roles.push((leader.id, "leader".into(), ball.pos));
                commands.push(self.lead(world, leader, ctx, skill, &ball, false));
                // The planned receiver waits at the pass point.
                if let Some(rid) = receiver
                    && let Some(r) = rest.iter().find(|r| r.id == rid).copied()
                    && let Some(plan) = self.pass
                {
                    rest.retain(|x| x.id != rid);
                    let obs = self.obstacles(world, r.id, ctx, false);
                    let cmd = if plan.kicked && ball.vel.norm() > 0.3 {
                        skills::one_touch_shot(skill, world, r, &ball, &obs, &skill.limits)
                            .unwrap_or_else(|| {
                                skills::receive(skill, r, &ball, &obs, &skill.limits)
                            })
                    } else {
                        let face = angle_of(ball.pos - plan.point);
                        let goal = plan.point - plan.dir * skill.touch_distance();
                        skills::go_to(
                            skill,
                            r,
                            goal,
                            face + std::f32::consts::PI * 0.0,
                            &obs,
                            &skill.limits,
                        )
                    };
                    commands.push(cmd);
                    self.roles.push((r.id, "receiver".into(), plan.point));
                }
            }
        }
        // Everyone else takes a position: defenders, markers, supporters.
        let slots = self.position_slots(world, ctx, rest.len(), ball_pos);
        let robot_list: Vec<(u32, Vec2)> = rest.iter().map(|r| (r.id, r.pos)).collect();
        let limits = skill.limits;
        let assigned = self.assigner.assign(&robot_list, &slots, |j, t| {
            crate::physics::time_2d(rest[j].pos, rest[j].vel, t, limits.vel_max, limits.acc_max)
        });
        for (name, id) in assigned {
            let Some(r) = rest.iter().find(|r| r.id == id) else {
                continue;
            };
            let target = slots
                .iter()
                .find(|s| s.name == name)
                .map_or(r.pos, |s| s.target);
            let obs = self.obstacles(world, r.id, ctx, false);
            let mut target = clamp_to_situation(target, &f, ctx, ball_pos);
            if matches!(
                ctx.situation,
                Situation::Stop | Situation::FreeKick { ours: false }
            ) && let Some(b) = ball
            {
                target = dodge_rolling_ball(target, r.pos, &b, skill);
            }
            self.roles.push((r.id, name.clone(), target));
            commands.push(skills::go_to(
                skill,
                r,
                target,
                angle_of(ball_pos - r.pos),
                &obs,
                &skill.limits,
            ));
        }
        // Robots without a slot stand still (more robots than slots cannot happen; be safe).
        for r in &rest {
            if !commands.iter().any(|c| c.id == r.id) {
                commands.push(RobotCommand::stop(r.id));
            }
        }
        commands
    }

    /// The robot that plays the ball: the pass receiver once the ball is on its way, else the
    /// one that reaches the ball first (never the set-piece kicker under the double-touch ban).
    fn pick_leader<'a>(
        &mut self,
        world: &World,
        robots: &[&'a Robot],
        ctx: &Context,
        skill: &SkillContext,
        ball: &Ball,
    ) -> Option<&'a Robot> {
        if let Some(plan) = self.pass {
            let expired = world.time - plan.since > if plan.kicked { 4.0 } else { 3.0 };
            if expired {
                self.pass = None;
            } else if plan.kicked {
                // The ball is travelling: the receiver becomes the leader once it is close.
                if let Some(r) = robots.iter().find(|r| r.id == plan.receiver)
                    && ((r.pos - ball.pos).norm() < 0.5 || ball.vel.norm() < 0.3)
                {
                    self.pass = None;
                    return Some(*r);
                }
            }
        }
        // Balls inside a defense area are the keeper's (ours) or out of reach (theirs).
        let f = &world.field;
        let placing = matches!(ctx.situation, Situation::Placement { .. });
        if !placing
            && (f.in_our_defense_area(ball.pos, skills::KEEPER_BALL_MARGIN)
                || f.in_their_defense_area(ball.pos, 0.05))
        {
            return None;
        }
        let candidates = robots.iter().filter(|r| Some(r.id) != self.no_touch);
        let current = self.pass.filter(|p| !p.kicked).map(|p| p.kicker);
        candidates
            .map(|r| {
                let t = if ball.vel.norm() > 0.3 {
                    skills::interception(skill, r, ball).map_or(1e3, |(_, t)| t)
                } else {
                    crate::physics::time_2d(
                        r.pos,
                        r.vel,
                        ball.pos,
                        skill.limits.vel_max,
                        skill.limits.acc_max,
                    )
                };
                let bonus = if Some(r.id) == current { 0.3 } else { 0.0 };
                (*r, t - bonus)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(r, _)| r)
    }

    /// The leader's command: set-piece kicks, placement, passes and shots.
    fn lead(
        &mut self,
        world: &World,
        leader: &Robot,
        ctx: &Context,
        skill: &SkillContext,
        ball: &Ball,
        is_goalie: bool,
    ) -> RobotCommand {
        let obs = self.obstacles(world, leader.id, ctx, is_goalie);
        let obs_no_ball: Vec<Obstacle> = obs
            .iter()
            .filter(|o| !matches!(o, Obstacle::Circle { center, .. } if (*center - ball.pos).norm() < 1e-3))
            .copied()
            .collect();
        match ctx.situation {
            Situation::Placement { target, .. } => {
                // The placer may cross defense areas (they are only fouls in play).
                let robots_only: Vec<Obstacle> = obs_no_ball
                    .iter()
                    .filter(|o| matches!(o, Obstacle::Circle { .. }))
                    .copied()
                    .collect();
                return self.place_ball(leader, ball, target, skill, &robots_only);
            }
            Situation::KickoffPrepare { .. } | Situation::PenaltyPrepare { .. } => {
                // Wait behind the ball, facing the opponent goal, without touching it.
                let spot = ball.pos - Vec2::new(0.25, 0.0);
                let mut no_ball = obs_no_ball.clone();
                no_ball.push(Obstacle::Circle {
                    center: ball.pos,
                    radius: 0.12,
                });
                return skills::go_to(skill, leader, spot, 0.0, &no_ball, &skill.limits);
            }
            _ => {}
        }
        // A moving ball (not our own kick leaving): go and meet it first.
        let just_kicked = self.pass.is_some_and(|p| p.kicked && p.kicker == leader.id);
        // (A ball on the leader's own dribbler moves with it: that one it keeps.)
        if ball.vel.norm() > 0.6 && !just_kicked && !skills::ball_at_kicker(skill, leader, ball) {
            return skills::receive(skill, leader, ball, &obs_no_ball, &skill.limits);
        }
        let set_piece = matches!(
            ctx.situation,
            Situation::Kickoff { .. } | Situation::FreeKick { .. } | Situation::Penalty { .. }
        );
        // The first contact in a set piece counts as the kick even when it is only a push:
        // from then on this robot may not touch the ball before another robot has.
        // The ball left its set-piece spot: whoever of ours stood at the spot took the kick
        // (even a push counts) and may not touch it again before another robot has.
        if set_piece
            && self.no_touch.is_none()
            && let Some(spot) = self.set_piece_ball
            && (spot - ball.pos).norm() > 0.02
            && (leader.pos - spot).norm() < skill.touch_distance() + 0.1
        {
            self.no_touch = Some(leader.id);
        }
        let decision = if matches!(ctx.situation, Situation::Penalty { .. }) {
            attack::shoot_decision(world, ball.pos, leader.id, &self.config).unwrap_or(
                Decision::Shoot {
                    point: world.field.their_goal(),
                    speed: self.config.kick.flat_max_speed,
                },
            )
        } else {
            self.decide(world, leader, ball, skill)
        };
        let (dir, kick): (Vec2, Option<Kick>) = match decision {
            Decision::Shoot { point, speed } => (
                point - ball.pos,
                Some(Kick {
                    mode: KickMode::Flat,
                    speed,
                }),
            ),
            Decision::Pass {
                receiver,
                point,
                kick,
            } => {
                let dir = kick.dir;
                let plan = self.pass.get_or_insert(PassPlan {
                    kicker: leader.id,
                    receiver,
                    point,
                    dir,
                    kick: kick.kick,
                    since: world.time,
                    kicked: false,
                });
                plan.point = point;
                plan.dir = dir;
                plan.kick = kick.kick;
                plan.receiver = receiver;
                (dir, Some(kick.kick))
            }
            Decision::Clear { dir, speed } => (
                dir,
                Some(Kick {
                    mode: KickMode::Chip,
                    speed,
                }),
            ),
            Decision::Hold { dir } => (dir, None),
        };
        let cmd = skills::kick_ball(
            skill,
            leader,
            ball,
            dir,
            kick,
            !set_piece,
            &obs_no_ball,
            &skill.limits,
        );
        if let Some(k) = cmd.kick {
            tracing::debug!(
                "kick t={:.2} robot {} at ({:.2},{:.2}) facing {:.1} deg, wanted {:.1} deg: {k:?} ({decision:?})",
                world.time,
                leader.id,
                leader.pos.x,
                leader.pos.y,
                leader.orientation.to_degrees(),
                dir.y.atan2(dir.x).to_degrees()
            );
            // Not yet `kicked`, nor the set-piece kick taken: a kicker fires only if the ball
            // touches it as the command arrives, so the kick counts once the ball is seen to
            // go (`observe_kick`, and the set-piece spot check above).
        }
        cmd
    }

    fn decide(
        &mut self,
        world: &World,
        leader: &Robot,
        ball: &Ball,
        skill: &SkillContext,
    ) -> Decision {
        // An opponent at the ball: no time to walk round it to a pass or a shot; play it away
        // first time, from the side the leader comes from (in grSim a lone attacker kept the
        // ball in our half for minutes while ours circled it).
        if ball.pos.x < 0.0 && attack::contested(world, ball) {
            self.pass = None;
            self.held = None;
            return attack::clearance(world, leader, ball, &self.config);
        }
        // Keep an unkicked plan for a while, so the receiver can get there.
        if let Some(p) = self.pass
            && !p.kicked
            && p.kicker == leader.id
            && world.time - p.since < 1.5
        {
            return Decision::Pass {
                receiver: p.receiver,
                point: p.point,
                kick: attack::PassKick {
                    dir: p.dir,
                    kick: p.kick,
                },
            };
        }
        self.pass = None;
        let _ = skill;
        if let Some((id, d, since)) = self.held
            && id == leader.id
            && world.time - since < 0.8
        {
            return d;
        }
        let d = attack::decide(world, leader, ball, &self.config, self.planner.as_mut());
        if matches!(d, Decision::Shoot { .. } | Decision::Clear { .. }) {
            self.held = Some((leader.id, d, world.time));
        }
        tracing::debug!(
            "decide t={:.2} leader {} ball ({:.2},{:.2}): {d:?}",
            world.time,
            leader.id,
            ball.pos.x,
            ball.pos.y
        );
        d
    }

    /// Ball placement: the placer stands on the target's side of the ball, facing it, takes it
    /// with the dribbler and pulls it back to the target (this works against walls and in the
    /// run-off area, where a robot could not get behind the ball), then releases and backs off.
    fn place_ball(
        &mut self,
        r: &Robot,
        ball: &Ball,
        target: Vec2,
        skill: &SkillContext,
        obs: &[Obstacle],
    ) -> RobotCommand {
        let to_target = target - ball.pos;
        let dist = to_target.norm();
        let touch = skill.touch_distance();
        let from_ball = r.pos - ball.pos;
        if dist < 0.06 && ball.vel.norm() < 0.2 {
            // Done: release and step back, well clear (a force start needs 0.5 m).
            let dir = if from_ball.norm() > 1e-3 {
                from_ball.normalize()
            } else {
                Vec2::new(-1.0, 0.0)
            };
            let mut o = obs.to_vec();
            o.push(Obstacle::Circle {
                center: ball.pos,
                radius: 0.1,
            });
            return skills::go_to(
                skill,
                r,
                ball.pos + dir * 0.7,
                angle_of(-dir),
                &o,
                &skill.limits,
            );
        }
        let side = if dist > 0.05 {
            to_target / dist
        } else if from_ball.norm() > 1e-3 {
            from_ball.normalize()
        } else {
            Vec2::new(-1.0, 0.0)
        };
        let face = angle_of(-side);
        let heading_err = skills::wrap(face - r.orientation).abs();
        let lateral = (from_ball - side * from_ball.dot(&side)).norm();
        // Carry once the ball is on the dribbler, and keep carrying while it stays near: a
        // single threshold a few cm out made the placer back off before it touched the ball
        // and hover there (a ball against the wall, approached slowly).
        let near = from_ball.norm();
        let holding = (near < touch + 0.012 && heading_err < 0.25)
            || (self.place_holding == Some(r.id) && near < touch + 0.04 && heading_err < 0.35);
        self.place_holding = holding.then_some(r.id);
        let mut limits = skill.limits;
        let goal = if holding {
            // Carry: the robot's centre goes where the ball must end, plus the kicker offset.
            limits.vel_max = (0.25 + 0.8 * dist).min(1.0);
            target + side * touch
        } else if from_ball.dot(&side) > 0.0 && lateral < 0.03 && heading_err < 0.15 {
            // Lined up on the ball's target side: creep in to take it.
            limits.vel_max = 0.4;
            ball.pos + side * (touch - 0.01)
        } else {
            ball.pos + side * (touch + 0.15)
        };
        let mut o: Vec<Obstacle> = obs.to_vec();
        if !holding && !(from_ball.dot(&side) > 0.0 && lateral < 0.03) {
            o.push(Obstacle::Circle {
                center: ball.pos,
                radius: 0.1,
            });
        }
        // The planner keeps goals within half the run-off area; a ball out there against the
        // wall must still be reached, so the placer may go up to the wall (less its radius).
        let mut reach = *skill.field;
        let wall_gap = skill.config.robot.radius + 0.01;
        reach.boundary_width = (2.0 * (reach.boundary_width - wall_gap)).max(reach.boundary_width);
        let skill = SkillContext {
            field: &reach,
            ..*skill
        };
        let mut cmd = skills::go_to(&skill, r, goal, face, &o, &limits);
        cmd.dribbler = 1.0;
        cmd
    }

    /// Positions for the robots that do not play the ball, best first.
    fn position_slots(&self, world: &World, ctx: &Context, n: usize, ball: Vec2) -> Vec<Slot> {
        let f = &world.field;
        let mut slots = Vec::new();
        let mut push = |name: String, target: Vec2| slots.push(Slot { name, target });
        match ctx.situation {
            Situation::KickoffPrepare { .. } | Situation::Kickoff { .. } => {
                let spots = [
                    (-0.9, 0.0),
                    (-1.2, 1.5),
                    (-1.2, -1.5),
                    (-2.5, 0.6),
                    (-2.5, -0.6),
                    (-0.3, 2.5),
                    (-0.3, -2.5),
                    (-3.5, 1.5),
                    (-3.5, -1.5),
                    (-2.0, 3.0),
                ];
                for (i, (x, y)) in spots.iter().enumerate() {
                    push(format!("kickoff{i}"), Vec2::new(*x, *y));
                }
            }
            Situation::PenaltyPrepare { ours } | Situation::Penalty { ours } => {
                // Everyone else 1 m behind the penalty mark line (towards the kicker's own half).
                let (line_x, sign) = if ours {
                    (f.their_penalty_mark().x - 1.0 - 0.3, -1.0)
                } else {
                    (f.our_penalty_mark().x + 1.0 + 0.3, 1.0)
                };
                for i in 0..n.max(1) {
                    let row = (i / 5) as f32;
                    let col = (i % 5) as f32 - 2.0;
                    push(
                        format!("penalty{i}"),
                        Vec2::new(line_x + sign * 0.4 * row, col * 0.6),
                    );
                }
            }
            _ => {
                let danger = ball.x < 1.0;
                push(
                    "defender0".into(),
                    skills::defender_spot(f, ball, 0.25, -DEFENDER_OFFSET),
                );
                push(
                    "defender1".into(),
                    skills::defender_spot(f, ball, 0.25, DEFENDER_OFFSET),
                );
                if danger {
                    // Mark, between them and the ball, the opponents their sweep says are the
                    // likeliest receivers, then those nearest our goal.
                    let mut threats: Vec<&Robot> = world
                        .theirs
                        .iter()
                        .filter(|t| (t.pos - ball).norm() > 0.6 && t.pos.x < 2.0)
                        .collect();
                    let rank = |t: &Robot| {
                        self.threat_ids
                            .iter()
                            .position(|&id| id == t.id)
                            .unwrap_or(usize::MAX)
                    };
                    threats.sort_by(|a, b| {
                        rank(a).cmp(&rank(b)).then(
                            (a.pos - f.our_goal())
                                .norm()
                                .total_cmp(&(b.pos - f.our_goal()).norm()),
                        )
                    });
                    // Not on the edge of our defense area: a marker there ends up pushing its
                    // man (or being pushed) into it. A man whose spot that clamp brings within
                    // touching distance stands at the area itself: the keeper and the
                    // defenders cover him, the marker takes the next.
                    let zone = guard::defense_zone(f, true, GUARD_OWN_AREA_MARGIN + 0.2);
                    let spots = threats.iter().filter_map(|t| {
                        let mut spot = t.pos + (ball - t.pos).normalize() * 0.35;
                        let (dist, n) = zone.distance(spot);
                        if dist < 0.0 {
                            spot -= n * dist;
                        }
                        ((spot - t.pos).norm() >= MARKER_MIN_GAP).then_some(spot)
                    });
                    for (i, spot) in spots.take(2).enumerate() {
                        push(format!("marker{i}"), spot);
                    }
                }
                // Supporters: spread over the opponent half, ahead of the ball.
                let base_x = (ball.x + 1.5).clamp(-1.0, f.half_length - f.defense_depth - 0.6);
                let spots = [
                    (base_x + 0.8, 1.8),
                    (base_x + 0.8, -1.8),
                    (base_x - 0.8, 2.8),
                    (base_x - 0.8, -2.8),
                    (base_x + 1.5, 0.2),
                    (base_x - 1.8, 0.9),
                    (base_x - 1.8, -0.9),
                    (base_x - 3.0, 0.0),
                    (base_x - 3.0, 2.5),
                    (base_x - 3.0, -2.5),
                ];
                for (i, &(x, y)) in spots.iter().enumerate() {
                    let (x, y): (f32, f32) = (x, y);
                    let p = Vec2::new(
                        x.clamp(
                            -f.half_length + f.defense_depth + 0.4,
                            f.half_length - f.defense_depth - 0.4,
                        ),
                        y.clamp(-f.half_width + 0.3, f.half_width - 0.3),
                    );
                    push(format!("support{i}"), p);
                }
            }
        }
        slots.truncate(n);
        slots
    }
}

/// The keeper's spot when it must keep the STOP distance: `target` if that is far enough from
/// the ball, else the nearest point of the circle round the ball that lies in the field (a ball
/// that rolled into the goal or along the goal line would otherwise pin the keeper beside it).
fn keeper_clear_of_ball(f: &Field, target: Vec2, ball: Vec2) -> Vec2 {
    let keep = STOP_DISTANCE + 0.1;
    if (target - ball).norm() >= keep {
        return target;
    }
    let d = target - ball;
    let base = if d.norm() > 1e-3 { d.y.atan2(d.x) } else { 0.0 };
    nearest_on_circle(ball, keep, base, |p| f.contains(p, -0.12))
        .unwrap_or(ball + Vec2::new(keep, 0.0))
}

/// The point of the circle (`center`, `radius`) nearest the direction `base` (an angle) where
/// `ok` holds: tried in steps of 0.17 rad to either side, up to half a turn.
fn nearest_on_circle(
    center: Vec2,
    radius: f32,
    base: f32,
    ok: impl Fn(Vec2) -> bool,
) -> Option<Vec2> {
    (0..=18)
        .flat_map(|i| [i as f32, -(i as f32)])
        .map(|i| {
            let a = base + i * 0.17;
            center + Vec2::new(a.cos(), a.sin()) * radius
        })
        .find(|p| ok(*p))
}

/// Robots closer than this (m, centre to ball) in STOP get out of the circle by [`escape_ball_circle`].
const ESCAPE_DISTANCE: f32 = 0.6;

/// In STOP (and before the opponents' free kick) a robot inside the STOP circle that is not
/// already leaving it drives straight out, the open way: to the nearest exit point on a circle
/// beyond [`ESCAPE_DISTANCE`] that it reaches on a straight line without leaving the run-off
/// area, crossing a goal's walls, entering a defense area (ours: field robots) or brushing the
/// ball. The planner, whose goal lies outside the circle, stalls inside it when the ball pins
/// the robot against the walls (a run-off corner, the keeper in its goal); choosing by the way
/// out, not by the first step, keeps a robot in a corner from heading deeper into it.
fn escape_ball_circle(
    world: &World,
    ball: Vec2,
    goalie: Option<u32>,
    skill: &SkillContext,
    out: &mut [RobotCommand],
) {
    let f = &world.field;
    let radius = skill.config.robot.radius;
    let speed = skill.limits.vel_max.min(STOP_SPEED);
    let (xmax, ymax) = (
        f.half_length + f.boundary_width - radius - 0.02,
        f.half_width + f.boundary_width - radius - 0.02,
    );
    let in_goal_walls = |p: Vec2| {
        p.x.abs() > f.half_length
            && p.y.abs() > f.goal_width / 2.0 - radius - 0.01
            && p.y.abs() < f.goal_width / 2.0 + radius + 0.03
    };
    // Closest a way out may pass the ball (centres): clear of a touch.
    let brush = radius + skills::BALL_RADIUS + 0.03;
    for c in out.iter_mut() {
        let Some(r) = world.our_robot(c.id) else {
            continue;
        };
        let away = r.pos - ball;
        let dist = away.norm();
        if !(1e-4..ESCAPE_DISTANCE).contains(&dist) || c.vel.dot(&(away / dist)) > 0.3 {
            continue;
        }
        let keeper = Some(r.id) == goalie;
        let open = |p: Vec2| {
            p.x.abs() <= xmax
                && p.y.abs() <= ymax
                && !in_goal_walls(p)
                && (keeper || !f.in_our_defense_area(p, GUARD_OWN_AREA_MARGIN))
                && !f.in_their_defense_area(p, GUARD_THEIR_AREA_MARGIN)
        };
        let way_open = |exit: Vec2| {
            (1..=8).all(|i| {
                let p = r.pos + (exit - r.pos) * (i as f32 / 8.0);
                open(p) && (p - ball).norm() >= brush.min(dist)
            })
        };
        let exit = (0..32)
            .map(|i| {
                let a = i as f32 * std::f32::consts::TAU / 32.0;
                ball + Vec2::new(a.cos(), a.sin()) * (ESCAPE_DISTANCE + 0.05)
            })
            .filter(|e| way_open(*e))
            .min_by(|a, b| (a - r.pos).norm().total_cmp(&(b - r.pos).norm()));
        if let Some(e) = exit {
            c.vel = (e - r.pos).normalize() * speed;
        }
    }
}

/// A ball rolling during a stoppage must pass every robot at the STOP distance too: a robot
/// near the rest of its path (or heading to a spot near it) steps aside, square to the path,
/// on its own side of it.
fn dodge_rolling_ball(target: Vec2, pos: Vec2, ball: &Ball, skill: &SkillContext) -> Vec2 {
    let speed = ball.vel.norm();
    if speed < 0.3 {
        return target;
    }
    let dir = ball.vel / speed;
    let roll = if ball.sliding {
        StraightBall::kicked(&skill.ball_params, ball.pos, ball.vel)
    } else {
        StraightBall::with_switch_speed(&skill.ball_params, ball.pos, ball.vel, speed)
    };
    let end = ball.pos + dir * roll.stop_distance();
    let keep = STOP_DISTANCE + 0.15;
    let near = |p: Vec2| motion::dist_point_segment(p, ball.pos, end) < keep;
    if !near(pos) && !near(target) {
        return target;
    }
    let normal = Vec2::new(-dir.y, dir.x);
    let side = if (pos - ball.pos).dot(&normal) >= 0.0 {
        1.0
    } else {
        -1.0
    };
    let along = (target - ball.pos).dot(&dir);
    let across = (target - ball.pos).dot(&normal) * side;
    ball.pos + dir * along + normal * side * across.max(keep + 0.1)
}

/// Moves a position target so it obeys the situation's placement rules.
fn clamp_to_situation(mut t: Vec2, f: &Field, ctx: &Context, ball: Vec2) -> Vec2 {
    match ctx.situation {
        Situation::KickoffPrepare { .. } | Situation::Kickoff { .. } => {
            // Own half, outside the centre circle.
            t.x = t.x.min(-0.15);
            if t.norm() < f.center_circle_radius + 0.25 {
                t = t.normalize() * (f.center_circle_radius + 0.25);
                t.x = t.x.min(-0.15);
            }
        }
        Situation::Stop | Situation::FreeKick { ours: false } => {
            let d = t - ball;
            let keep = STOP_DISTANCE + 0.15;
            if d.norm() < keep {
                let dir = if d.norm() > 1e-3 {
                    d.normalize()
                } else {
                    (f.our_goal() - ball).normalize()
                };
                // On the circle around the ball, the nearest spot that is outside both defense
                // areas (near our area the straight push would land inside it, and the area
                // then pushes the robot back into the circle).
                let clear = |p: Vec2| {
                    !f.in_our_defense_area(p, DEFENSE_CLEARANCE + 0.05)
                        && !f.in_their_defense_area(p, DEFENSE_CLEARANCE + 0.05)
                        && f.contains(p, 0.0)
                };
                let base = dir.y.atan2(dir.x);
                t = nearest_on_circle(ball, keep, base, clear).unwrap_or(ball + dir * keep);
            }
        }
        _ => {}
    }
    t
}

/// The kick that a `Decision::Pass` carries.
pub use attack::PassKick;

#[cfg(test)]
mod tests;
