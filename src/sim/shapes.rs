//! Contact geometry: the robot's body (a disk with a flat front where the kicker sits), static
//! wall segments, and the closest-point queries the contact solver needs.

use crate::geometry::Vec2;

/// A contact: the point on the obstacle's surface closest to a query point and the outward
/// normal there (pointing from the obstacle towards the query point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    pub point: Vec2,
    pub normal: Vec2,
    /// Distance from the query point to the surface; negative when inside.
    pub distance: f32,
}

/// Rotates `v` by `angle` (counter-clockwise).
pub fn rotate(v: Vec2, angle: f32) -> Vec2 {
    let (s, c) = angle.sin_cos();
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Closest surface point of a robot body to `q`, in the robot's own frame (kicker towards +x):
/// the disk of `radius` cut by the chord at `front` from the centre.
pub fn robot_contact_local(q: Vec2, radius: f32, front: f32) -> Contact {
    let half_chord = (radius * radius - front * front).max(0.0).sqrt();
    let r = q.norm();
    let inside = r < radius && q.x < front;
    if inside {
        // Leave by the nearer face.
        let to_front = front - q.x;
        let to_arc = radius - r;
        if to_front < to_arc || r < 1e-9 {
            let point = Vec2::new(front, q.y);
            return Contact {
                point,
                normal: Vec2::new(1.0, 0.0),
                distance: -to_front,
            };
        }
        let normal = q / r;
        return Contact {
            point: normal * radius,
            normal,
            distance: -to_arc,
        };
    }
    let point = if q.x >= front && q.y.abs() <= half_chord {
        Vec2::new(front, q.y)
    } else {
        let on_arc = if r > 1e-9 {
            q * (radius / r)
        } else {
            Vec2::new(-radius, 0.0)
        };
        if on_arc.x > front {
            Vec2::new(front, half_chord.copysign(q.y))
        } else {
            on_arc
        }
    };
    let d = q - point;
    let distance = d.norm();
    let normal = if distance > 1e-9 {
        d / distance
    } else {
        Vec2::new(1.0, 0.0)
    };
    Contact {
        point,
        normal,
        distance,
    }
}

/// The same query for a robot at `pos` with heading `orientation`, in the global frame.
pub fn robot_contact(q: Vec2, pos: Vec2, orientation: f32, radius: f32, front: f32) -> Contact {
    let local = robot_contact_local(rotate(q - pos, -orientation), radius, front);
    Contact {
        point: pos + rotate(local.point, orientation),
        normal: rotate(local.normal, orientation),
        distance: local.distance,
    }
}

/// A static wall: a segment with no thickness.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub a: Vec2,
    pub b: Vec2,
}

impl Segment {
    pub fn new(a: Vec2, b: Vec2) -> Self {
        Self { a, b }
    }

    pub fn contact(&self, q: Vec2) -> Contact {
        let ab = self.b - self.a;
        let t = ((q - self.a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
        let point = self.a + ab * t;
        let d = q - point;
        let distance = d.norm();
        let normal = if distance > 1e-9 {
            d / distance
        } else {
            let n = Vec2::new(-ab.y, ab.x);
            n / n.norm()
        };
        Contact {
            point,
            normal,
            distance,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_face_and_arc() {
        let c = robot_contact_local(Vec2::new(0.2, 0.0), 0.09, 0.073);
        assert_eq!(c.point, Vec2::new(0.073, 0.0));
        assert!((c.distance - 0.127).abs() < 1e-6);
        let c = robot_contact_local(Vec2::new(-0.2, 0.0), 0.09, 0.073);
        assert!((c.point - Vec2::new(-0.09, 0.0)).norm() < 1e-6);
        assert!((c.normal - Vec2::new(-1.0, 0.0)).norm() < 1e-6);
        // Beyond the chord's end: the corner.
        let c = robot_contact_local(Vec2::new(0.2, 0.06), 0.09, 0.073);
        assert!((c.point.x - 0.073).abs() < 1e-6 && c.point.y > 0.05);
        // Inside, near the front: pushed out through the front.
        let c = robot_contact_local(Vec2::new(0.07, 0.0), 0.09, 0.073);
        assert!(c.distance < 0.0 && c.normal == Vec2::new(1.0, 0.0));
    }

    #[test]
    fn global_frame_rotates_with_the_robot() {
        let c = robot_contact(
            Vec2::new(1.0, 1.2),
            Vec2::new(1.0, 1.0),
            std::f32::consts::FRAC_PI_2,
            0.09,
            0.073,
        );
        assert!(
            (c.point - Vec2::new(1.0, 1.073)).norm() < 1e-5,
            "{:?}",
            c.point
        );
        assert!((c.normal - Vec2::new(0.0, 1.0)).norm() < 1e-5);
    }

    #[test]
    fn segment_distance() {
        let s = Segment::new(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0));
        let c = s.contact(Vec2::new(0.5, 0.3));
        assert!((c.distance - 0.3).abs() < 1e-6);
        assert_eq!(c.normal, Vec2::new(0.0, 1.0));
        let c = s.contact(Vec2::new(2.0, 0.0));
        assert!((c.distance - 1.0).abs() < 1e-6);
    }
}
