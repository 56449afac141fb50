//! The simulated world: robots that follow velocity commands under acceleration limits, the
//! ball (two-phase roll and chip hops, see `ball.rs`), kicker, dribbler, and the contacts between
//! them and the walls. Everything is in the global (vision) frame, SI units.
//!
//! Contacts are solved by hand on purpose: the bodies are a few disks with a flat face and a
//! dozen wall segments, so closed-form closest-point queries are exact, cheap (a full 11 v 11
//! match runs hundreds of times faster than real time on 2 cores) and deterministic for a seed.

use super::ball::SimBall;
use super::shapes::{Contact, Segment, robot_contact, rotate};
use crate::command::Kick;
use crate::config::{Config, Division, KickMode, SimConfig, TeamColor};
use crate::geometry::{Field, Vec2};
use crate::physics::BallParams;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What one robot is told to do (global frame).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RobotInput {
    pub vel: Vec2,
    pub angular: f32,
    /// Fires if the ball is at the kicker in the next step, and clears after that step either
    /// way: grSim kicks only when the ball touches the kicker as the command arrives (a kick
    /// sent a frame early is lost), and this simulator must not be kinder.
    pub kick: Option<Kick>,
    pub dribbler: f32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimRobot {
    pub team: TeamColor,
    pub id: u32,
    pub pos: Vec2,
    pub vel: Vec2,
    pub orientation: f32,
    pub angular_vel: f32,
    /// Robots taken off the field (simulation protocol `present = false`) do not move or collide.
    pub present: bool,
    pub input: RobotInput,
}

/// Something that happened to the ball during a step, for the game controller and statistics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WorldEvent {
    Touch {
        team: TeamColor,
        id: u32,
    },
    Kick {
        team: TeamColor,
        id: u32,
        mode: KickMode,
        speed: f32,
        dir: Vec2,
    },
}

/// Body and kicker sizes shared by all robots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    pub radius: f32,
    pub height: f32,
    pub front: f32,
}

pub struct SimWorld {
    pub field: Field,
    pub cfg: SimConfig,
    pub ball_params: BallParams,
    pub body: Body,
    pub robots: Vec<SimRobot>,
    pub ball: SimBall,
    /// Simulated time (s) since the start.
    pub time: f64,
    pub steps: u64,
    /// Index into `robots` of the robot holding the ball with its dribbler.
    pub dribbling: Option<usize>,
    /// The robot that kicked last and when (s): its dribbler does not catch that ball again
    /// at once ([`KICK_RELEASE`]).
    last_kick: Option<(usize, f64)>,
    walls: Vec<Segment>,
    goal_walls: Vec<Segment>,
    events: Vec<WorldEvent>,
    rng: ChaCha8Rng,
}

/// How long (s) a kicker's dribbler leaves the ball it kicked alone, as grSim's does: after a
/// kick its kicker stays in the kicking state for 10 of its 60 Hz steps and holds no ball
/// meanwhile (src/robot.cpp `Kicker::step`). Without it a chip or a pass slower than the
/// roller's catch speed (2 m/s relative) was caught again the next step while the dribbler
/// still spun: a chip took three or four kicks to leave, standing at the kicker while
/// opponents closed in.
const KICK_RELEASE: f64 = 10.0 / 60.0;

/// The field a simulator division plays on.
pub fn division_field(config: &Config) -> Field {
    match config.sim.division {
        Division::A => Field::from_config(&config.field),
        Division::B => Field::division_b(),
    }
}

pub fn robots_per_team(division: Division) -> u32 {
    match division {
        Division::A => 11,
        Division::B => 6,
    }
}

impl SimWorld {
    /// A world with both teams in their own halves (blue on −x) and the ball on the centre spot.
    pub fn new(config: &Config, seed: u64) -> Self {
        let field = division_field(config);
        let n = robots_per_team(config.sim.division);
        let mut robots = Vec::new();
        for team in [TeamColor::Blue, TeamColor::Yellow] {
            let sign = if team == TeamColor::Blue { -1.0 } else { 1.0 };
            for id in 0..n {
                let p = formation_slot(&field, id, n);
                robots.push(SimRobot {
                    team,
                    id,
                    pos: Vec2::new(sign * p.x, sign * p.y),
                    vel: Vec2::zeros(),
                    orientation: if sign < 0.0 {
                        0.0
                    } else {
                        std::f32::consts::PI
                    },
                    angular_vel: 0.0,
                    present: true,
                    input: RobotInput::default(),
                });
            }
        }
        let (walls, goal_walls) = walls(&field);
        Self {
            field,
            cfg: config.sim.clone(),
            ball_params: config.ball_params(),
            body: Body {
                radius: config.robot.radius,
                height: config.robot.height,
                front: config.robot.kicker_offset,
            },
            robots,
            ball: SimBall::at_rest(Vec2::zeros()),
            time: 0.0,
            steps: 0,
            dribbling: None,
            last_kick: None,
            walls,
            goal_walls,
            events: Vec::new(),
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    pub fn dt(&self) -> f32 {
        1.0 / self.cfg.step_hz as f32
    }

    pub fn robot_index(&self, team: TeamColor, id: u32) -> Option<usize> {
        self.robots
            .iter()
            .position(|r| r.team == team && r.id == id)
    }

    pub fn set_input(&mut self, team: TeamColor, id: u32, input: RobotInput) {
        if let Some(i) = self.robot_index(team, id) {
            self.robots[i].input = input;
        }
    }

    /// Everything that happened to the ball since the last call.
    pub fn take_events(&mut self) -> Vec<WorldEvent> {
        std::mem::take(&mut self.events)
    }

    /// Puts the ball down at `pos` moving at `vel`: it slides first, as a kicked ball does (so
    /// does grSim's, put down by a replacement packet with a velocity).
    pub fn teleport_ball(&mut self, pos: Vec2, vel: Vec2) {
        self.ball = SimBall::at_rest(pos);
        self.ball.set_sliding(vel, &self.ball_params);
        self.dribbling = None;
    }

    pub fn teleport_robot(&mut self, team: TeamColor, id: u32, pos: Vec2, orientation: f32) {
        if let Some(i) = self.robot_index(team, id) {
            let r = &mut self.robots[i];
            r.pos = pos;
            r.orientation = orientation;
            r.vel = Vec2::zeros();
            r.angular_vel = 0.0;
            r.present = true;
        }
    }

    /// Whether the ball touches robot `i`'s kicker (grSim's infrared sensor). grSim's kicker
    /// plate sits 0.0805 m out (centre-from-kicker 0.073 plus its 5 mm thickness) and senses a
    /// ball centre up to 0.0315 m beyond its middle: up to ~1.8 cm past contact with a face at
    /// `front`; a ball its dribbler holds sits there, 1.7 cm out.
    pub fn ball_at_kicker(&self, i: usize) -> bool {
        let r = &self.robots[i];
        if !r.present || self.ball.z > 0.05 {
            return false;
        }
        let q = rotate(self.ball.pos - r.pos, -r.orientation);
        let br = self.cfg.ball_radius;
        q.x >= self.body.front - 0.005 && q.x <= self.body.front + br + 0.018 && q.y.abs() <= 0.04
    }

    /// One physics step of `1 / step_hz`.
    pub fn step(&mut self) {
        let dt = self.dt();
        self.move_robots(dt);
        self.robot_contacts();
        self.kick_and_dribble();
        // A kick request lives one step, fired or not (see `RobotInput::kick`).
        for r in &mut self.robots {
            r.input.kick = None;
        }
        if self.dribbling.is_none() {
            self.move_ball(dt);
        }
        self.time += dt as f64;
        self.steps += 1;
    }

    fn move_robots(&mut self, dt: f32) {
        let (vmax, amax) = (self.cfg.vel_max, self.cfg.acc_max);
        let (wmax, awmax) = (self.cfg.vel_max_w, self.cfg.acc_max_w);
        for r in self.robots.iter_mut().filter(|r| r.present) {
            let mut target = r.input.vel;
            if target.norm() > vmax {
                target *= vmax / target.norm();
            }
            let mut dv = target - r.vel;
            if dv.norm() > amax * dt {
                dv *= amax * dt / dv.norm();
            }
            r.vel += dv;
            r.pos += r.vel * dt;
            let w = r.input.angular.clamp(-wmax, wmax);
            r.angular_vel += (w - r.angular_vel).clamp(-awmax * dt, awmax * dt);
            r.orientation = wrap_angle(r.orientation + r.angular_vel * dt);
        }
    }

    /// Robots push each other apart (inelastic) and stay inside the walls.
    fn robot_contacts(&mut self) {
        let rr = self.body.radius;
        let n = self.robots.len();
        for i in 0..n {
            for j in i + 1..n {
                let (a, b) = (self.robots[i], self.robots[j]);
                if !a.present || !b.present {
                    continue;
                }
                let d = b.pos - a.pos;
                let dist = d.norm();
                if dist >= 2.0 * rr || dist < 1e-9 {
                    continue;
                }
                let normal = d / dist;
                let push = normal * (2.0 * rr - dist) / 2.0;
                let closing = (b.vel - a.vel).dot(&normal);
                let dv = if closing < 0.0 {
                    normal * closing / 2.0
                } else {
                    Vec2::zeros()
                };
                self.robots[i].pos -= push;
                self.robots[i].vel += dv;
                self.robots[j].pos += push;
                self.robots[j].vel -= dv;
            }
        }
        let (walls, goal_walls) = (&self.walls, &self.goal_walls);
        for r in self.robots.iter_mut().filter(|r| r.present) {
            for wall in walls.iter().chain(goal_walls) {
                let c = wall.contact(r.pos);
                if c.distance < rr {
                    // Walls face the field: the inward side of a wall is where the robot is.
                    r.pos = c.point + c.normal * rr;
                    let vn = r.vel.dot(&c.normal);
                    if vn < 0.0 {
                        r.vel -= c.normal * vn;
                    }
                }
            }
        }
    }

    fn kick_and_dribble(&mut self) {
        let mut holder = None;
        for i in 0..self.robots.len() {
            if !self.ball_at_kicker(i) {
                continue;
            }
            let r = self.robots[i];
            if let Some(kick) = r.input.kick {
                self.kick(i, kick);
                self.dribbling = None;
                return;
            }
            let ball_rel = (self.ball.vel - r.vel).norm();
            let holding = self.dribbling == Some(i);
            let just_kicked = self
                .last_kick
                .is_some_and(|(k, t)| k == i && self.time - t < KICK_RELEASE);
            if r.input.dribbler > 0.0
                && !just_kicked
                && r.vel.norm() <= self.cfg.dribble_max_speed
                && r.angular_vel.abs() <= self.cfg.dribble_max_turn
                && (holding || ball_rel < 2.0)
                && holder.is_none()
            {
                holder = Some(i);
            }
        }
        if let Some(prev) = self.dribbling {
            if holder != Some(prev) {
                // Released: the ball rolls on with the speed it had at the front.
                let v = self.ball.vel;
                self.ball.set_rolling(v);
            }
        }
        self.dribbling = holder;
        if let Some(i) = holder {
            let r = self.robots[i];
            let offset = rotate(
                Vec2::new(self.body.front + self.cfg.ball_radius, 0.0),
                r.orientation,
            );
            self.ball.pos = r.pos + offset;
            let v = r.vel + Vec2::new(-offset.y, offset.x) * r.angular_vel;
            self.ball.set_rolling(v);
            self.ball.z = 0.0;
            self.ball.vz = 0.0;
            self.events.push(WorldEvent::Touch {
                team: r.team,
                id: r.id,
            });
        }
    }

    fn kick(&mut self, i: usize, kick: Kick) {
        let r = self.robots[i];
        let cfg = &self.cfg;
        let speed_noise = 1.0 + cfg.kick_speed_noise * gaussian(&mut self.rng);
        let angle_noise = cfg.kick_angle_noise * gaussian(&mut self.rng);
        let speed = kick.speed.clamp(0.0, cfg.kick_max_speed) * cfg.kick_efficiency * speed_noise;
        let dir = rotate(Vec2::new(1.0, 0.0), r.orientation + angle_noise);
        self.ball.pos = r.pos
            + rotate(
                Vec2::new(self.body.front + cfg.ball_radius, 0.0),
                r.orientation,
            );
        self.ball.hops = 0;
        self.last_kick = Some((i, self.time));
        match kick.mode {
            KickMode::Flat => {
                self.ball.z = 0.0;
                self.ball.vz = 0.0;
                self.ball.set_sliding(dir * speed, &self.ball_params);
            }
            KickMode::Chip => {
                let a = self.ball_params.chip.angle_deg.to_radians();
                self.ball.set_rolling(dir * speed * a.cos());
                self.ball.vz = speed * a.sin();
            }
        }
        self.events.push(WorldEvent::Touch {
            team: r.team,
            id: r.id,
        });
        self.events.push(WorldEvent::Kick {
            team: r.team,
            id: r.id,
            mode: kick.mode,
            speed,
            dir,
        });
    }

    fn move_ball(&mut self, dt: f32) {
        // Sub-steps keep every move shorter than 2 cm, so a 6.5 m/s ball cannot pass through a
        // robot (18 cm) or sink deep into it between two contact checks.
        let reach = self.ball.vel.norm() * dt;
        let n = ((reach / 0.02).ceil() as u32).clamp(1, 16);
        let sub = dt / n as f32;
        for _ in 0..n {
            self.ball.advance(sub, &self.ball_params);
            self.ball_contacts();
        }
    }

    fn ball_contacts(&mut self) {
        let br = self.cfg.ball_radius;
        if self.ball.z < self.body.height {
            for i in 0..self.robots.len() {
                let r = self.robots[i];
                if !r.present {
                    continue;
                }
                let c = robot_contact(
                    self.ball.pos,
                    r.pos,
                    r.orientation,
                    self.body.radius,
                    self.body.front,
                );
                if c.distance > br + 0.002 {
                    continue;
                }
                self.events.push(WorldEvent::Touch {
                    team: r.team,
                    id: r.id,
                });
                let lever = c.point - r.pos;
                let surface_vel = r.vel + Vec2::new(-lever.y, lever.x) * r.angular_vel;
                self.bounce(c, surface_vel, self.cfg.ball_robot_restitution);
            }
        }
        let e = self.cfg.ball_wall_restitution;
        for k in 0..self.walls.len() + self.goal_walls.len() {
            let wall = if k < self.walls.len() {
                self.walls[k]
            } else {
                self.goal_walls[k - self.walls.len()]
            };
            // The goal is 0.16 m high: a ball above it flies over.
            if k >= self.walls.len() && self.ball.z > 0.16 {
                continue;
            }
            let c = wall.contact(self.ball.pos);
            if c.distance < br {
                self.bounce(c, Vec2::zeros(), e);
            }
        }
    }

    /// Resolves a ball contact: out of the surface, normal speed reflected with restitution `e`
    /// relative to the surface's own velocity; a ball that bounced on the ground slides again.
    fn bounce(&mut self, c: Contact, surface_vel: Vec2, e: f32) {
        let br = self.cfg.ball_radius;
        if c.distance < br {
            self.ball.pos = c.point + c.normal * br;
        }
        let rel = self.ball.vel - surface_vel;
        let vn = rel.dot(&c.normal);
        if vn < 0.0 {
            let v = self.ball.vel - c.normal * ((1.0 + e) * vn);
            if self.ball.in_air() {
                self.ball.vel = v;
            } else {
                self.ball.set_sliding(v, &self.ball_params);
            }
        }
    }
}

/// Standing positions for robot `id` of `n` in the negative half (mirrored for the other team):
/// the keeper on the goal line, the rest spread over the half.
pub fn formation_slot(field: &Field, id: u32, n: u32) -> Vec2 {
    if id == 0 {
        return Vec2::new(field.half_length - 0.2, 0.0);
    }
    let k = id - 1;
    let cols = 3;
    let rows = (n - 1).div_ceil(cols).max(1);
    let col = k % cols;
    let row = k / cols;
    let x = field.half_length * (0.2 + 0.6 * (col as f32 + 0.5) / cols as f32);
    let y = field.half_width * 0.8 * (2.0 * (row as f32 + 0.5) / rows as f32 - 1.0);
    Vec2::new(x, y)
}

/// The outer walls at the boundary, and each goal's back and side walls.
fn walls(f: &Field) -> (Vec<Segment>, Vec<Segment>) {
    let (x, y) = (
        f.half_length + f.boundary_width,
        f.half_width + f.boundary_width,
    );
    let c = [
        Vec2::new(-x, -y),
        Vec2::new(x, -y),
        Vec2::new(x, y),
        Vec2::new(-x, y),
    ];
    let outer = (0..4).map(|i| Segment::new(c[i], c[(i + 1) % 4])).collect();
    let mut goals = Vec::new();
    for s in [-1.0f32, 1.0] {
        let (line, back, hw) = (
            s * f.half_length,
            s * (f.half_length + f.goal_depth),
            f.goal_width / 2.0,
        );
        goals.push(Segment::new(Vec2::new(back, -hw), Vec2::new(back, hw)));
        goals.push(Segment::new(Vec2::new(line, -hw), Vec2::new(back, -hw)));
        goals.push(Segment::new(Vec2::new(line, hw), Vec2::new(back, hw)));
    }
    (outer, goals)
}

pub fn wrap_angle(a: f32) -> f32 {
    let two_pi = std::f32::consts::TAU;
    let mut a = a % two_pi;
    if a > std::f32::consts::PI {
        a -= two_pi;
    } else if a <= -std::f32::consts::PI {
        a += two_pi;
    }
    a
}

/// A standard normal draw (Box–Muller), so no extra distribution crate is needed.
pub fn gaussian(rng: &mut ChaCha8Rng) -> f32 {
    let u1: f32 = rng.random::<f32>().max(1e-12);
    let u2: f32 = rng.random::<f32>();
    (-2.0 * u1.ln()).sqrt() * (std::f32::consts::TAU * u2).cos()
}
