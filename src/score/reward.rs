//! The paper's reward for a pass: how threatening the point where the ball ends up is,
//! r = e^(−x/4.33) (x = distance to the centre of the opponent goal, m), plus 10 when the ball
//! enters the opponent defense area and 50 for a goal. Losing the ball ends the episode and
//! earns nothing.

use crate::geometry::{Field, Vec2};

/// Length scale of the threat (m): the paper's 4.33.
pub const THREAT_SCALE: f32 = 4.33;
/// Bonus for the ball entering the opponent defense area.
pub const DEFENSE_AREA_BONUS: f32 = 10.0;
/// Bonus for a goal.
pub const GOAL_BONUS: f32 = 50.0;

/// How a pass (or an episode step) ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// A teammate has the ball at the point.
    Received,
    /// We scored.
    Goal,
    /// An opponent got it, or it left the field: the episode ends.
    Lost,
}

/// e^(−x/4.33), x = distance from `p` to the opponent goal centre: 1 on the goal, ≈0.06 at the
/// far end of a 12 m field.
pub fn threat(field: &Field, p: Vec2) -> f32 {
    (-(field.their_goal() - p).norm() / THREAT_SCALE).exp()
}

/// The reward of a step whose ball ended at `p` with this outcome.
pub fn reward(field: &Field, p: Vec2, outcome: Outcome) -> f32 {
    match outcome {
        Outcome::Lost => 0.0,
        Outcome::Received => {
            let bonus = if field.in_their_defense_area(p, 0.0) {
                DEFENSE_AREA_BONUS
            } else {
                0.0
            };
            threat(field, p) + bonus
        }
        Outcome::Goal => threat(field, p) + DEFENSE_AREA_BONUS + GOAL_BONUS,
    }
}

/// Whether the outcome ends the episode (the ball is lost, or the goal resets play).
pub fn is_terminal(outcome: Outcome) -> bool {
    !matches!(outcome, Outcome::Received)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn threat_is_one_at_the_goal_and_falls_off_by_the_paper_scale() {
        let f = Field::default();
        let g = f.their_goal();
        assert!((threat(&f, g) - 1.0).abs() < 1e-6);
        let p = g - Vec2::new(4.33, 0.0);
        assert!((threat(&f, p) - (-1.0f32).exp()).abs() < 1e-6);
        // Monotone in distance.
        assert!(threat(&f, Vec2::new(2.0, 0.0)) > threat(&f, Vec2::new(0.0, 0.0)));
    }

    #[test]
    fn bonuses_for_defense_area_and_goal_and_nothing_for_a_loss() {
        let f = Field::default();
        let inside = f.their_goal() - Vec2::new(0.3, 0.0);
        let outside = Vec2::new(0.0, 0.0);
        assert!((reward(&f, inside, Outcome::Received) - (threat(&f, inside) + 10.0)).abs() < 1e-5);
        assert!((reward(&f, outside, Outcome::Received) - threat(&f, outside)).abs() < 1e-6);
        assert!((reward(&f, inside, Outcome::Goal) - (threat(&f, inside) + 60.0)).abs() < 1e-4);
        assert_eq!(reward(&f, inside, Outcome::Lost), 0.0);
        assert!(is_terminal(Outcome::Lost) && is_terminal(Outcome::Goal));
        assert!(!is_terminal(Outcome::Received));
    }
}
