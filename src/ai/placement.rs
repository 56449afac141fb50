//! Ball placement by one of ours.

use super::motion::Obstacle;
use super::{Team, skills};
use crate::command::RobotCommand;
use crate::geometry::Vec2;
use crate::world::{Ball, Robot};
use skills::{SkillContext, angle_of};

impl Team {
    /// Ball placement: the placer stands on the target's side of the ball, facing it, takes it
    /// with the dribbler and pulls it back to the target (this works against walls and in the
    /// run-off area, where a robot could not get behind the ball), then releases and backs off.
    pub(super) fn place_ball(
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
}
