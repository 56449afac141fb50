//! What the page and the PNG figures draw alike: the field's markings from its geometry and the
//! feasible set's colour scale. The page gets both from the server (the markings in every
//! frame's `field`, the scale in the first message), so the two cannot drift apart.

use super::frame::{FieldView, P2};
use serde::{Deserialize, Serialize};

/// The score scale (viridis, five stops): 0 = worst, 1 = best of a set.
pub const SCORE_SCALE: [[u8; 3]; 5] = [
    [68, 1, 84],
    [59, 82, 139],
    [33, 145, 140],
    [94, 201, 98],
    [253, 231, 37],
];

/// The colour of score `s` (0..1, clamped) on [`SCORE_SCALE`].
pub fn score_rgb(s: f32) -> [u8; 3] {
    let n = SCORE_SCALE.len() - 1;
    let x = if s.is_finite() {
        s.clamp(0.0, 1.0)
    } else {
        0.0
    } * n as f32;
    let i = (x as usize).min(n - 1);
    let f = x - i as f32;
    let (a, b) = (SCORE_SCALE[i], SCORE_SCALE[i + 1]);
    std::array::from_fn(|k| (a[k] as f32 + (b[k] as f32 - a[k] as f32) * f).round() as u8)
}

/// Team colours as the page and the figures draw them.
pub const BLUE: [u8; 3] = [47, 123, 255];
pub const YELLOW: [u8; 3] = [255, 212, 0];
pub const BALL: [u8; 3] = [255, 138, 0];

/// The style a page takes from the server (in its first message).
pub fn page_style() -> serde_json::Value {
    serde_json::json!({ "scale": SCORE_SCALE, "blue": BLUE, "yellow": YELLOW, "ball": BALL })
}

/// The field's markings (m, vision frame): white lines, the goals' walls, the centre circle.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FieldMarks {
    /// Touch and goal lines, halfway line, both defense areas: open polylines.
    pub lines: Vec<Vec<P2>>,
    /// Each goal's walls (post, back, post).
    pub goals: Vec<Vec<P2>>,
    pub center_radius: f32,
}

impl FieldMarks {
    pub fn of(f: &FieldView) -> Self {
        let (hl, hw) = (f.length / 2.0, f.width / 2.0);
        let mut lines = vec![
            vec![[-hl, -hw], [hl, -hw], [hl, hw], [-hl, hw], [-hl, -hw]],
            vec![[0.0, -hw], [0.0, hw]],
        ];
        let mut goals = Vec::new();
        for s in [-1.0f32, 1.0] {
            let (x, inner) = (s * hl, s * (hl - f.defense_depth));
            let dw = f.defense_width / 2.0;
            lines.push(vec![[x, -dw], [inner, -dw], [inner, dw], [x, dw]]);
            let (gw, back) = (f.goal_width / 2.0, s * (hl + f.goal_depth));
            goals.push(vec![[x, -gw], [back, -gw], [back, gw], [x, gw]]);
        }
        Self {
            lines,
            goals,
            center_radius: f.center_radius,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_runs_from_its_first_to_its_last_stop() {
        assert_eq!(score_rgb(0.0), SCORE_SCALE[0]);
        assert_eq!(score_rgb(1.0), SCORE_SCALE[4]);
        assert_eq!(score_rgb(0.5), SCORE_SCALE[2]);
        assert_eq!(score_rgb(-3.0), SCORE_SCALE[0]);
        assert_eq!(score_rgb(f32::NAN), SCORE_SCALE[0]);
        let mid = score_rgb(0.125);
        assert!(
            mid[1] > SCORE_SCALE[0][1] && mid[1] < SCORE_SCALE[1][1],
            "{mid:?}"
        );
    }

    #[test]
    fn marks_follow_the_geometry() {
        let f = FieldView::default();
        let m = FieldMarks::of(&f);
        assert_eq!(m.lines.len(), 4);
        assert_eq!(m.goals.len(), 2);
        // The defense area of −x reaches defense_depth into the field.
        let area = &m.lines[2];
        assert!((area[1][0] - (-f.length / 2.0 + f.defense_depth)).abs() < 1e-6);
        // The goal's back wall lies goal_depth behind the line.
        assert!((m.goals[1][1][0] - (f.length / 2.0 + f.goal_depth)).abs() < 1e-6);
    }
}
