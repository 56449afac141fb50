//! The baseline team: the nearest robot goes to the ball and shoots at the goal (or passes
//! forward when the goal is far), a keeper on the goal line, the others hold positions; it obeys
//! HALT, STOP and the opponent's set pieces. Simple on purpose: it is the opponent before the
//! real AI exists and the yardstick after.

use super::team::TeamAi;
use super::world::formation_slot;
use crate::command::{Commands, Kick, RobotCommand};
use crate::config::{Config, KickMode, TeamColor};
use crate::geometry::{Field, Vec2};
use crate::proto::Referee;
use crate::proto::referee::Command;
use crate::world::{Robot, World};

const STOP_SPEED: f32 = 1.2;
const KEEP_AWAY: f32 = 0.65;
const SHOT_SPEED: f32 = 6.0;

/// What the referee allows now, from this team's side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Mode {
    Halt,
    /// STOP, or the opponent's set piece before the ball moved: keep away from the ball.
    KeepAway {
        slow: bool,
    },
    /// Our kickoff preparation: only the kicker near the ball.
    OurKickoffPrepare,
    TheirKickoffPrepare,
    Play,
}

pub struct BaselineAi {
    color: TeamColor,
    vel_max: f32,
    acc_max: f32,
    /// Command counter and ball position when the current command started.
    last_counter: Option<u32>,
    ball_at_command: Vec2,
    /// Whether the last kickoff preparation was ours (NORMAL_START does not say whose it is).
    kickoff_ours: bool,
}

impl BaselineAi {
    pub fn new(color: TeamColor, config: &Config) -> Self {
        Self {
            color,
            vel_max: config.robot.vel_max.min(3.0),
            acc_max: config.robot.acc_max.min(3.5),
            last_counter: None,
            ball_at_command: Vec2::zeros(),
            kickoff_ours: false,
        }
    }

    /// What the referee allows now (also used by the sparring teams, which play like the
    /// baseline outside of open play).
    pub(crate) fn mode(&mut self, world: &World, referee: &Referee) -> Mode {
        let ball = world.ball.map(|b| b.pos).unwrap_or_default();
        if self.last_counter != Some(referee.command_counter) {
            self.last_counter = Some(referee.command_counter);
            self.ball_at_command = ball;
        }
        let moved = (ball - self.ball_at_command).norm() > 0.05;
        let blue = self.color == TeamColor::Blue;
        let command = Command::try_from(referee.command).unwrap_or(Command::Halt);
        let ours = |b: Command, y: Command| (command == b && blue) || (command == y && !blue);
        match command {
            Command::Halt | Command::TimeoutBlue | Command::TimeoutYellow => Mode::Halt,
            Command::Stop | Command::BallPlacementBlue | Command::BallPlacementYellow => {
                Mode::KeepAway { slow: true }
            }
            Command::PrepareKickoffBlue | Command::PrepareKickoffYellow => {
                self.kickoff_ours =
                    ours(Command::PrepareKickoffBlue, Command::PrepareKickoffYellow);
                if self.kickoff_ours {
                    Mode::OurKickoffPrepare
                } else {
                    Mode::TheirKickoffPrepare
                }
            }
            Command::NormalStart => {
                // After a kickoff preparation: the kicking team plays, the other waits for
                // the ball to move.
                if self.kickoff_ours || moved {
                    Mode::Play
                } else {
                    Mode::KeepAway { slow: false }
                }
            }
            Command::DirectFreeBlue
            | Command::DirectFreeYellow
            | Command::PreparePenaltyBlue
            | Command::PreparePenaltyYellow => {
                let mine = ours(Command::DirectFreeBlue, Command::DirectFreeYellow)
                    || ours(Command::PreparePenaltyBlue, Command::PreparePenaltyYellow);
                if mine || moved {
                    Mode::Play
                } else {
                    Mode::KeepAway { slow: false }
                }
            }
            _ => Mode::Play,
        }
    }
}

impl TeamAi for BaselineAi {
    fn name(&self) -> &str {
        "baseline"
    }

    fn tick(&mut self, world: &World, referee: &Referee) -> Commands {
        let mode = self.mode(world, referee);
        let Some(ball) = world.ball else {
            return Commands::stop_all(world.ours.iter().map(|r| r.id));
        };
        if mode == Mode::Halt {
            return Commands::stop_all(world.ours.iter().map(|r| r.id));
        }
        let f = world.field;
        let n = world.ours.len() as u32;
        let vmax = if matches!(mode, Mode::KeepAway { slow: true }) {
            STOP_SPEED
        } else {
            self.vel_max
        };
        // The chaser: the field robot nearest to the ball (the keeper clears its own area).
        let ball_in_our_area = f.in_our_defense_area(ball.pos, 0.0);
        let chaser = if ball_in_our_area {
            world.ours.iter().find(|r| r.id == 0).map(|r| r.id)
        } else {
            world
                .ours
                .iter()
                .filter(|r| r.id != 0)
                .min_by(|a, b| {
                    (a.pos - ball.pos)
                        .norm()
                        .total_cmp(&(b.pos - ball.pos).norm())
                })
                .map(|r| r.id)
        };
        let mut out = Vec::with_capacity(world.ours.len());
        for r in &world.ours {
            let cmd = match mode {
                Mode::Play if Some(r.id) == chaser => self.attack(world, r, ball.pos),
                Mode::OurKickoffPrepare if Some(r.id) == chaser => {
                    let spot = ball.pos - Vec2::new(0.25, 0.0);
                    self.go_to(r, spot, 0.0, vmax)
                }
                _ if r.id == 0 => {
                    let y = (ball.pos.y * 0.5)
                        .clamp(-f.goal_width / 2.0 + 0.1, f.goal_width / 2.0 - 0.1);
                    let spot = Vec2::new(-f.half_length + 0.12, y);
                    let face = angle_of(ball.pos - r.pos);
                    self.go_to(r, spot, face, vmax)
                }
                _ => {
                    let slot = formation_slot(&f, r.id, n);
                    let mut spot = Vec2::new(-slot.x, slot.y);
                    if mode == Mode::Play {
                        // Move up with the ball.
                        spot.x = (spot.x + ball.pos.x * 0.5)
                            .clamp(-f.half_length + 0.5, f.half_length - 0.5);
                    }
                    if matches!(mode, Mode::OurKickoffPrepare | Mode::TheirKickoffPrepare) {
                        spot.x = spot.x.min(-0.3);
                        if spot.norm() < f.center_circle_radius + 0.3 {
                            spot = spot.normalize() * (f.center_circle_radius + 0.3);
                        }
                    }
                    if matches!(mode, Mode::KeepAway { .. } | Mode::TheirKickoffPrepare) {
                        spot = keep_away(spot, ball.pos);
                    }
                    let spot = out_of_defense_areas(&f, spot);
                    self.go_to(r, spot, angle_of(ball.pos - r.pos), vmax)
                }
            };
            out.push(cmd);
        }
        Commands { robots: out }
    }
}

impl BaselineAi {
    /// Behind the ball, facing the target, then through it with the kicker armed.
    fn attack(&self, world: &World, r: &Robot, ball: Vec2) -> RobotCommand {
        let f = world.field;
        let goal = f.their_goal();
        let (target, speed) = if (goal - ball).norm() > 5.0 {
            // Too far to shoot: pass to the most advanced teammate ahead of the ball.
            match world
                .ours
                .iter()
                .filter(|m| m.id != r.id && m.pos.x > ball.x + 0.5)
                .max_by(|a, b| a.pos.x.total_cmp(&b.pos.x))
            {
                Some(m) => {
                    let d = (m.pos - ball).norm();
                    (m.pos, (1.0 + 0.5 * d).clamp(2.0, 5.0))
                }
                None => (goal, SHOT_SPEED),
            }
        } else {
            (goal, SHOT_SPEED)
        };
        let dir = (target - ball)
            .try_normalize(1e-6)
            .unwrap_or(Vec2::new(1.0, 0.0));
        let behind = ball - dir * 0.2;
        let to_ball = ball - r.pos;
        let heading = angle_of(dir);
        let aligned = angle_diff(r.orientation, heading).abs() < 0.15;
        let on_line = {
            let along = to_ball.dot(&dir);
            let across = (to_ball - dir * along).norm();
            along > 0.0 && across < 0.04
        };
        if f.in_their_defense_area(ball, 0.1) || (r.id != 0 && f.in_our_defense_area(ball, 0.1)) {
            // Do not follow the ball into a defense area.
            let spot = out_of_defense_areas(&f, ball);
            return self.go_to(r, spot, heading, self.vel_max);
        }
        if aligned && on_line && to_ball.norm() < 0.35 {
            let mut cmd = self.go_to(r, ball + dir * 0.1, heading, 1.5);
            cmd.kick = Some(Kick {
                mode: KickMode::Flat,
                speed,
            });
            return cmd;
        }
        // Go around the ball when in front of it.
        let mut spot = behind;
        if to_ball.dot(&dir) < 0.05 && to_ball.norm() < 0.4 {
            let side = Vec2::new(-dir.y, dir.x);
            let s = if side.dot(&(r.pos - ball)) >= 0.0 {
                1.0
            } else {
                -1.0
            };
            spot = ball - dir * 0.15 + side * (0.3 * s);
        }
        self.go_to(r, spot, heading, self.vel_max)
    }

    /// Bang-bang-like approach: full speed, braking in time for the target.
    fn go_to(&self, r: &Robot, target: Vec2, heading: f32, vmax: f32) -> RobotCommand {
        let d = target - r.pos;
        let dist = d.norm();
        let speed = (2.0 * self.acc_max * 0.8 * dist).sqrt().min(vmax);
        let vel = if dist > 0.005 {
            d / dist * speed
        } else {
            Vec2::zeros()
        };
        let err = angle_diff(r.orientation, heading);
        let angular = (err * 6.0).clamp(-8.0, 8.0);
        RobotCommand {
            id: r.id,
            vel,
            angular,
            kick: None,
            dribbler: 0.0,
        }
    }
}

fn keep_away(spot: Vec2, ball: Vec2) -> Vec2 {
    let d = spot - ball;
    if d.norm() < KEEP_AWAY {
        let dir = d.try_normalize(1e-6).unwrap_or(Vec2::new(-1.0, 0.0));
        ball + dir * KEEP_AWAY
    } else {
        spot
    }
}

/// `p` moved out of both defense areas (and a margin) along x.
pub(crate) fn out_of_defense_areas(f: &Field, p: Vec2) -> Vec2 {
    let margin = 0.25;
    let edge = f.half_length - f.defense_depth - margin;
    let mut p = p;
    if p.x.abs() > edge && p.y.abs() < f.defense_width / 2.0 + margin {
        p.x = edge.copysign(p.x);
    }
    p
}

pub fn angle_of(v: Vec2) -> f32 {
    v.y.atan2(v.x)
}

/// `b − a`, wrapped to (−π, π].
pub fn angle_diff(a: f32, b: f32) -> f32 {
    super::world::wrap_angle(b - a)
}
