//! Sweep scenes: a ball, a leader (our kicker) and robots of both teams, read from TOML or
//! made at random (reproducible from a seed).
//!
//! ```toml
//! leader = 4            # our robot that kicks (excluded from the receivers)
//! goalie = 0            # optional: our goalkeeper's id
//! [ball]
//! pos = [0.5, -1.0]
//! [[robots]]
//! team = "ours"         # or "theirs"
//! id = 4
//! pos = [0.4, -1.0]
//! vel = [0.0, 0.0]      # optional, default 0
//! orientation = 0.0     # optional, default 0
//! ```

use crate::geometry::{Field, Vec2};
use crate::world::{Ball, Robot, World};
use anyhow::{Context, bail};
use rand::{Rng, SeedableRng};
use serde::Deserialize;
use std::path::Path;

/// Which team a robot plays for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Team {
    Ours,
    Theirs,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    leader: u32,
    #[serde(default)]
    goalie: Option<u32>,
    ball: BallEntry,
    #[serde(default)]
    robots: Vec<RobotEntry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BallEntry {
    pos: [f32; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotEntry {
    team: Team,
    id: u32,
    pos: [f32; 2],
    #[serde(default)]
    vel: [f32; 2],
    #[serde(default)]
    orientation: f32,
}

/// A situation to sweep: the world, our kicker and (optionally) our goalkeeper.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub world: World,
    pub leader: u32,
    pub goalie: Option<u32>,
}

impl Scene {
    /// Parses a scene; `name` is used in error messages.
    pub fn from_toml_str(name: &str, text: &str, field: Field) -> anyhow::Result<Self> {
        let f: SceneFile = toml::from_str(text).with_context(|| format!("in scene file {name}"))?;
        let mut world = World::empty(field);
        world.ball = Some(Ball::at_rest(v(f.ball.pos)));
        for r in &f.robots {
            let robot = Robot {
                id: r.id,
                pos: v(r.pos),
                vel: v(r.vel),
                orientation: r.orientation,
                angular_vel: 0.0,
            };
            let all = [r.pos[0], r.pos[1], r.vel[0], r.vel[1], r.orientation];
            if all.iter().any(|x| !x.is_finite()) {
                bail!(
                    "in scene file {name}: robot {:?} {} has a non-finite value",
                    r.team,
                    r.id
                );
            }
            let list = match r.team {
                Team::Ours => &mut world.ours,
                Team::Theirs => &mut world.theirs,
            };
            if list.iter().any(|x| x.id == r.id) {
                bail!(
                    "in scene file {name}: robot {:?} {} appears twice",
                    r.team,
                    r.id
                );
            }
            list.push(robot);
        }
        if !f.ball.pos.iter().all(|x| x.is_finite()) {
            bail!("in scene file {name}: the ball position is not finite");
        }
        world.ours.sort_by_key(|r| r.id);
        world.theirs.sort_by_key(|r| r.id);
        if world.our_robot(f.leader).is_none() {
            bail!(
                "in scene file {name}: leader {} is not one of our robots",
                f.leader
            );
        }
        Ok(Self {
            world,
            leader: f.leader,
            goalie: f.goalie,
        })
    }

    pub fn load(path: &Path, field: Field) -> anyhow::Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read scene file {}", path.display()))?;
        Self::from_toml_str(&path.display().to_string(), &text, field)
    }

    /// A reproducible 11 v 11 scene: robots anywhere on the field with speeds up to 2 m/s, the
    /// ball anywhere, our robot 0 as goalkeeper near our goal, and our leader (id 1) just behind
    /// the ball.
    pub fn random(seed: u64, field: Field) -> Self {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let (hl, hw) = (field.half_length, field.half_width);
        let point = |rng: &mut rand_chacha::ChaCha8Rng| {
            Vec2::new(rng.random_range(-hl..hl), rng.random_range(-hw..hw))
        };
        let ball = point(&mut rng);
        let mut world = World::empty(field);
        world.ball = Some(Ball::at_rest(ball));
        for team in [Team::Ours, Team::Theirs] {
            for id in 0..11u32 {
                let pos = match (team, id) {
                    (Team::Ours, 0) => Vec2::new(-hl + 0.3, rng.random_range(-0.5..0.5)),
                    (Team::Ours, 1) => {
                        let a: f32 = rng.random_range(0.0..std::f32::consts::TAU);
                        ball - 0.09 * Vec2::new(a.cos(), a.sin())
                    }
                    _ => point(&mut rng),
                };
                let speed: f32 = rng.random_range(0.0..2.0);
                let a: f32 = rng.random_range(0.0..std::f32::consts::TAU);
                let vel = if (team, id) == (Team::Ours, 1) {
                    Vec2::zeros()
                } else {
                    speed * Vec2::new(a.cos(), a.sin())
                };
                let r = Robot {
                    id,
                    pos,
                    vel,
                    orientation: a,
                    angular_vel: 0.0,
                };
                match team {
                    Team::Ours => world.ours.push(r),
                    Team::Theirs => world.theirs.push(r),
                }
            }
        }
        Self {
            world,
            leader: 1,
            goalie: Some(0),
        }
    }

    /// The scene as TOML (the format [`Self::from_toml_str`] reads).
    pub fn to_toml(&self) -> String {
        let mut s = format!("leader = {}\n", self.leader);
        if let Some(g) = self.goalie {
            s += &format!("goalie = {g}\n");
        }
        let b = self.world.ball.map(|b| b.pos).unwrap_or_default();
        s += &format!("\n[ball]\npos = [{:?}, {:?}]\n", b.x, b.y);
        for (team, list) in [("ours", &self.world.ours), ("theirs", &self.world.theirs)] {
            for r in list {
                s += &format!(
                    "\n[[robots]]\nteam = \"{team}\"\nid = {}\npos = [{:?}, {:?}]\nvel = [{:?}, {:?}]\norientation = {:?}\n",
                    r.id, r.pos.x, r.pos.y, r.vel.x, r.vel.y, r.orientation
                );
            }
        }
        s
    }
}

fn v(a: [f32; 2]) -> Vec2 {
    Vec2::new(a[0], a[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_scenes_are_reproducible_and_round_trip_through_toml() {
        let a = Scene::random(7, Field::default());
        assert_eq!(a, Scene::random(7, Field::default()));
        assert_ne!(a, Scene::random(8, Field::default()));
        assert_eq!(a.world.ours.len(), 11);
        assert_eq!(a.world.theirs.len(), 11);
        let b = Scene::from_toml_str("x", &a.to_toml(), Field::default()).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn bad_scenes_name_the_problem() {
        let e = Scene::from_toml_str(
            "s.toml",
            "leader = 3\n[ball]\npos = [0.0, 0.0]\n",
            Field::default(),
        )
        .unwrap_err();
        assert!(format!("{e:#}").contains("leader 3"), "{e:#}");
        let e = Scene::from_toml_str(
            "s.toml",
            "leader = 3\n[bal]\npos = [0.0, 0.0]\n",
            Field::default(),
        )
        .unwrap_err();
        assert!(format!("{e:#}").contains("s.toml"), "{e:#}");
    }
}
