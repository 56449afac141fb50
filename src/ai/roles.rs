//! Role assignment: which robot takes which position, by cost minimization every frame.
//!
//! The Hungarian method (`pathfinding::kuhn_munkres`) finds the assignment of robots to role
//! targets with the least total cost (the time each robot needs to get there). A robot keeps
//! its role of the last frame at a discount (`hysteresis`), so two nearly equal choices do not
//! swap back and forth each frame.

use crate::geometry::Vec2;
use pathfinding::prelude::{Matrix, kuhn_munkres};
use std::collections::HashMap;

/// A slot to fill: a name that stays the same across frames and where it wants a robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Slot {
    pub name: String,
    pub target: Vec2,
}

/// Remembers last frame's assignment for the hysteresis.
#[derive(Clone, Debug, Default)]
pub struct RoleAssigner {
    last: HashMap<String, u32>,
    /// Cost discount (s) for keeping last frame's robot.
    pub hysteresis: f32,
}

impl RoleAssigner {
    pub fn new(hysteresis: f32) -> Self {
        Self {
            last: HashMap::new(),
            hysteresis,
        }
    }

    /// Assigns robots to slots (at most one robot each; extra slots stay empty, extra robots
    /// get none). `cost(robot index, slot target)` is the time for that robot to get there.
    /// Returns (slot name, robot id) pairs in slot order.
    pub fn assign(
        &mut self,
        robots: &[(u32, Vec2)],
        slots: &[Slot],
        cost: impl Fn(usize, Vec2) -> f32,
    ) -> Vec<(String, u32)> {
        let n_slots = slots.len().min(robots.len());
        if n_slots == 0 {
            self.last.clear();
            return Vec::new();
        }
        let slots = &slots[..n_slots];
        // Rows: slots, columns: robots (kuhn_munkres needs rows <= columns). It maximizes, so
        // weights are negated costs, in integer milliseconds.
        let mut weights = Matrix::new(n_slots, robots.len(), 0i64);
        for (i, slot) in slots.iter().enumerate() {
            for (j, (id, _)) in robots.iter().enumerate() {
                let mut c = cost(j, slot.target);
                if !c.is_finite() {
                    c = 1e4;
                }
                if self.last.get(&slot.name) == Some(id) {
                    c -= self.hysteresis;
                }
                weights[(i, j)] = -(c * 1000.0).round() as i64;
            }
        }
        let (_, columns) = kuhn_munkres(&weights);
        let result: Vec<(String, u32)> = slots
            .iter()
            .zip(columns)
            .map(|(slot, j)| (slot.name.clone(), robots[j].0))
            .collect();
        self.last = result.iter().cloned().collect();
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dist(robots: &[(u32, Vec2)]) -> impl Fn(usize, Vec2) -> f32 + '_ {
        move |j, t| (robots[j].1 - t).norm()
    }

    #[test]
    fn nearest_robots_fill_the_slots() {
        let robots = [
            (1, Vec2::new(0.0, 0.0)),
            (2, Vec2::new(5.0, 0.0)),
            (3, Vec2::new(-5.0, 0.0)),
        ];
        let slots = [
            Slot {
                name: "a".into(),
                target: Vec2::new(4.0, 0.0),
            },
            Slot {
                name: "b".into(),
                target: Vec2::new(-4.0, 0.0),
            },
        ];
        let mut r = RoleAssigner::new(0.3);
        let got = r.assign(&robots, &slots, dist(&robots));
        assert_eq!(got, vec![("a".to_string(), 2), ("b".to_string(), 3)]);
    }

    #[test]
    fn hysteresis_keeps_a_nearly_equal_choice() {
        let mut robots = vec![(1, Vec2::new(0.0, 0.0)), (2, Vec2::new(0.1, 0.0))];
        let slots = [Slot {
            name: "a".into(),
            target: Vec2::new(1.0, 0.0),
        }];
        let mut r = RoleAssigner::new(0.3);
        assert_eq!(r.assign(&robots, &slots, dist(&robots))[0].1, 2);
        // Robot 1 becomes slightly closer: robot 2 keeps the role.
        robots[0].1 = Vec2::new(0.15, 0.0);
        assert_eq!(r.assign(&robots, &slots, dist(&robots))[0].1, 2);
        // Much closer: it switches.
        robots[0].1 = Vec2::new(0.9, 0.0);
        assert_eq!(r.assign(&robots, &slots, dist(&robots))[0].1, 1);
    }

    #[test]
    fn more_slots_than_robots() {
        let robots = [(4, Vec2::new(0.0, 0.0))];
        let slots = [
            Slot {
                name: "a".into(),
                target: Vec2::new(1.0, 0.0),
            },
            Slot {
                name: "b".into(),
                target: Vec2::new(2.0, 0.0),
            },
        ];
        let got = RoleAssigner::new(0.3).assign(&robots, &slots, dist(&robots));
        assert_eq!(got, vec![("a".to_string(), 4)]);
    }
}
