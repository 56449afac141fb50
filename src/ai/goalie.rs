//! Our keeper, situation by situation: in play the `skills::goalie` skill; at their penalty
//! on the goal line until the kick; in stoppages at its spot, clear of the ball.

use super::motion::Obstacle;
use super::rules::keeper_clear_of_ball;
use super::{Context, Situation, Team, skills};
use crate::command::RobotCommand;
use crate::geometry::Vec2;
use crate::world::{Robot, World};
use skills::{SkillContext, angle_of};

impl Team {
    pub(super) fn goalie(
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
        let opponents: Vec<Vec2> = world.theirs.iter().map(|r| r.pos).collect();
        match ctx.situation {
            // Only in play may the keeper go for the ball.
            Situation::Running => skills::goalie(
                skill,
                g,
                ball,
                &opponents,
                &obs,
                &skill.limits,
                skills::OUR_KEEPER,
            ),
            Situation::PenaltyPrepare { ours: false } | Situation::Penalty { ours: false } => {
                // On the goal line until the kick.
                let y = ball.map_or(0.0, |b| (b.pos.y * 0.2).clamp(-0.3, 0.3));
                let target = Vec2::new(-world.field.half_length + 0.09, y);
                let mut cmd = skills::go_to(skill, g, target, 0.0, &[], &skill.limits);
                if matches!(ctx.situation, Situation::Penalty { .. })
                    && let Some(b) = ball
                    && b.vel.x < -0.3
                {
                    cmd = skills::goalie(
                        skill,
                        g,
                        ball,
                        &opponents,
                        &[],
                        &skill.limits,
                        skills::OUR_KEEPER,
                    );
                }
                cmd
            }
            _ => {
                // Stay home, on the line to the ball, without touching it.
                let mut cmd =
                    skills::goalie(skill, g, None, &[], &obs, &skill.limits, skills::OUR_KEEPER);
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
}
