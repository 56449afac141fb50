//! Field geometry in SI units, in our normalized frame (our goal at −x).
//!
//! Built from config (`[field]`) and replaced by the vision geometry packet when one arrives
//! (`field.use_geometry`), because real venues vary by ±10 %.

use crate::config::FieldConfig;
use crate::proto::{SslFieldShapeType, SslGeometryFieldSize};

/// The working 2D vector of the whole core (f32: the GPU path mirrors the CPU maths).
pub type Vec2 = nalgebra::Vector2<f32>;

/// The field, in metres. The origin is the centre, x along the length.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Field {
    /// Half the distance between the goal lines.
    pub half_length: f32,
    /// Half the distance between the touch lines.
    pub half_width: f32,
    pub goal_width: f32,
    pub goal_depth: f32,
    /// Defense area depth (from the goal line into the field) and width (along the goal line).
    pub defense_depth: f32,
    pub defense_width: f32,
    /// Run-off area outside the lines.
    pub boundary_width: f32,
    pub penalty_mark_distance: f32,
    pub center_circle_radius: f32,
}

impl Default for Field {
    fn default() -> Self {
        Self::from_config(&FieldConfig::default())
    }
}

impl Field {
    pub fn from_config(c: &FieldConfig) -> Self {
        Self {
            half_length: c.length / 2.0,
            half_width: c.width / 2.0,
            goal_width: c.goal_width,
            goal_depth: c.goal_depth,
            defense_depth: c.defense_depth,
            defense_width: c.defense_width,
            boundary_width: c.boundary_width,
            penalty_mark_distance: c.penalty_mark_distance,
            center_circle_radius: c.center_circle_radius,
        }
    }

    /// Division B sizes, for tests and the 6 v 6 simulator.
    pub fn division_b() -> Self {
        Self {
            half_length: 4.5,
            half_width: 3.0,
            goal_width: 1.0,
            goal_depth: 0.18,
            defense_depth: 1.0,
            defense_width: 2.0,
            boundary_width: 0.3,
            penalty_mark_distance: 6.0,
            center_circle_radius: 0.5,
        }
    }

    /// From a vision geometry packet (mm). Sizes the packet leaves unset (penalty area, centre
    /// circle, penalty mark are optional) come from the field lines when they are there, else
    /// from `fallback`. Returns `None` for a packet with a non-positive length or width.
    pub fn from_geometry(g: &SslGeometryFieldSize, fallback: &Field) -> Option<Self> {
        if g.field_length <= 0 || g.field_width <= 0 {
            return None;
        }
        let mm = |v: i32| v as f32 / 1000.0;
        let positive = |v: Option<i32>| v.filter(|v| *v > 0).map(mm);
        let (line_depth, line_width) = penalty_from_lines(g);
        let mut f = Field {
            half_length: mm(g.field_length) / 2.0,
            half_width: mm(g.field_width) / 2.0,
            goal_width: if g.goal_width > 0 {
                mm(g.goal_width)
            } else {
                fallback.goal_width
            },
            goal_depth: if g.goal_depth > 0 {
                mm(g.goal_depth)
            } else {
                fallback.goal_depth
            },
            defense_depth: positive(g.penalty_area_depth)
                .or(line_depth)
                .unwrap_or(fallback.defense_depth),
            defense_width: positive(g.penalty_area_width)
                .or(line_width)
                .unwrap_or(fallback.defense_width),
            boundary_width: mm(g.boundary_width.max(0)),
            penalty_mark_distance: positive(g.goal_center_to_penalty_mark)
                .unwrap_or(fallback.penalty_mark_distance),
            center_circle_radius: positive(g.center_circle_radius)
                .or_else(|| {
                    g.field_arcs
                        .iter()
                        .find(|a| a.radius > 0.0)
                        .map(|a| a.radius / 1000.0)
                })
                .unwrap_or(fallback.center_circle_radius),
        };
        // A field scaled from the fallback: keep the defense area proportionate when nothing
        // said otherwise and the fallback would not fit.
        if f.defense_width >= 2.0 * f.half_width || f.defense_depth >= f.half_length {
            f.defense_depth = fallback.defense_depth.min(f.half_length / 2.0);
            f.defense_width = fallback.defense_width.min(f.half_width);
        }
        Some(f)
    }

    /// Inside the playing area (the lines count as inside), grown by `margin` (may be negative).
    pub fn contains(&self, p: Vec2, margin: f32) -> bool {
        p.x.abs() <= self.half_length + margin && p.y.abs() <= self.half_width + margin
    }

    /// Centre of the goal we defend.
    pub fn our_goal(&self) -> Vec2 {
        Vec2::new(-self.half_length, 0.0)
    }

    /// Centre of the goal we attack.
    pub fn their_goal(&self) -> Vec2 {
        Vec2::new(self.half_length, 0.0)
    }

    /// The two posts of the goal we attack (y < 0 first).
    pub fn their_posts(&self) -> [Vec2; 2] {
        let hw = self.goal_width / 2.0;
        [
            Vec2::new(self.half_length, -hw),
            Vec2::new(self.half_length, hw),
        ]
    }

    /// The two posts of the goal we defend (y < 0 first).
    pub fn our_posts(&self) -> [Vec2; 2] {
        let hw = self.goal_width / 2.0;
        [
            Vec2::new(-self.half_length, -hw),
            Vec2::new(-self.half_length, hw),
        ]
    }

    /// Inside our defense area grown by `margin`.
    pub fn in_our_defense_area(&self, p: Vec2, margin: f32) -> bool {
        p.x <= -self.half_length + self.defense_depth + margin
            && p.y.abs() <= self.defense_width / 2.0 + margin
    }

    /// Inside the opponent's defense area grown by `margin`.
    pub fn in_their_defense_area(&self, p: Vec2, margin: f32) -> bool {
        p.x >= self.half_length - self.defense_depth - margin
            && p.y.abs() <= self.defense_width / 2.0 + margin
    }

    /// Inside either goal (behind the goal line, between the posts, within the goal depth).
    pub fn in_goal(&self, p: Vec2) -> Option<Side> {
        if p.y.abs() > self.goal_width / 2.0 || p.x.abs() > self.half_length + self.goal_depth {
            return None;
        }
        if p.x < -self.half_length {
            Some(Side::Ours)
        } else if p.x > self.half_length {
            Some(Side::Theirs)
        } else {
            None
        }
    }

    /// Our penalty mark (where the opponent's penalty kicker stands).
    pub fn our_penalty_mark(&self) -> Vec2 {
        Vec2::new(-self.half_length + self.penalty_mark_distance, 0.0)
    }

    /// The penalty mark in front of the goal we attack.
    pub fn their_penalty_mark(&self) -> Vec2 {
        Vec2::new(self.half_length - self.penalty_mark_distance, 0.0)
    }
}

/// Which team's half or goal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Side {
    Ours,
    Theirs,
}

/// Penalty area (depth, width) from the field lines, when the packet has them. Lines are found
/// by type or, for older sources, by name (`LeftPenaltyStretch`, `LeftFieldLeftPenaltyStretch`).
fn penalty_from_lines(g: &SslGeometryFieldSize) -> (Option<f32>, Option<f32>) {
    let half_length = g.field_length as f32 / 2.0;
    let is = |l: &crate::proto::SslFieldLineSegment, t: SslFieldShapeType, name: &str| {
        l.r#type == Some(t as i32) || l.name == name
    };
    let mut depth = None;
    let mut width = None;
    for l in &g.field_lines {
        if is(
            l,
            SslFieldShapeType::LeftPenaltyStretch,
            "LeftPenaltyStretch",
        ) {
            // The stretch parallel to the goal line: its length is the width, its x the depth.
            width = Some((l.p1.y - l.p2.y).abs() / 1000.0);
            depth = Some((half_length - l.p1.x.abs()) / 1000.0);
        } else if is(
            l,
            SslFieldShapeType::LeftFieldLeftPenaltyStretch,
            "LeftFieldLeftPenaltyStretch",
        ) && depth.is_none()
        {
            depth = Some((l.p1.x - l.p2.x).abs() / 1000.0);
        }
    }
    (depth.filter(|d| *d > 0.0), width.filter(|w| *w > 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::proto::{SslFieldLineSegment, Vector2f};

    fn packet(lines: Vec<SslFieldLineSegment>) -> SslGeometryFieldSize {
        SslGeometryFieldSize {
            field_length: 9000,
            field_width: 6000,
            goal_width: 1000,
            goal_depth: 180,
            boundary_width: 300,
            field_lines: lines,
            ..Default::default()
        }
    }

    #[test]
    fn geometry_in_mm_becomes_metres_and_unset_areas_come_from_lines() {
        let stretch = SslFieldLineSegment {
            name: "LeftPenaltyStretch".into(),
            p1: Vector2f {
                x: -3500.0,
                y: -1000.0,
            },
            p2: Vector2f {
                x: -3500.0,
                y: 1000.0,
            },
            thickness: 10.0,
            r#type: None,
        };
        let f = Field::from_geometry(&packet(vec![stretch]), &Field::default()).unwrap();
        assert_eq!(f.half_length, 4.5);
        assert_eq!(f.half_width, 3.0);
        assert_eq!(f.goal_width, 1.0);
        assert!((f.defense_depth - 1.0).abs() < 1e-6, "{}", f.defense_depth);
        assert!((f.defense_width - 2.0).abs() < 1e-6);
    }

    #[test]
    fn bad_geometry_is_refused() {
        let mut p = packet(vec![]);
        p.field_length = 0;
        assert!(Field::from_geometry(&p, &Field::default()).is_none());
    }

    #[test]
    fn areas_and_goals() {
        let f = Field::default();
        assert!(f.in_our_defense_area(Vec2::new(-5.5, 0.0), 0.0));
        assert!(!f.in_our_defense_area(Vec2::new(-3.0, 0.0), 0.0));
        assert!(f.in_their_defense_area(Vec2::new(5.0, 1.7), 0.0));
        assert!(!f.in_their_defense_area(Vec2::new(5.0, 1.9), 0.0));
        assert_eq!(f.in_goal(Vec2::new(6.05, 0.3)), Some(Side::Theirs));
        assert_eq!(f.in_goal(Vec2::new(-6.05, 0.3)), Some(Side::Ours));
        assert_eq!(f.in_goal(Vec2::new(6.05, 1.0)), None);
        assert!(f.contains(Vec2::new(6.0, 4.5), 0.0));
        assert!(!f.contains(Vec2::new(6.01, 0.0), 0.0));
    }
}
