//! `config/grsim.toml` models grSim's ball: stop distance within 3 % of grSim's measured table
//! (protocols.md, "How grSim behaves": a ball put down moving, noise off) at 1, 2, 4 and 6 m/s,
//! and stop time within 3 % at 2, 4 and 6 m/s. (The built-in ball fails it: 6.21 m at 4 m/s.)
//! Our simulator with that profile does the same with a ball put down moving (it slides first,
//! as grSim's does).

use std::path::PathBuf;
use tikitaka::cli::probe::GRSIM_BALL as GRSIM;
use tikitaka::config::Config;
use tikitaka::geometry::Vec2;
use tikitaka::physics::StraightBall;
use tikitaka::sim::world::SimWorld;

fn grsim_config() -> Config {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("config/grsim.toml");
    Config::load(&[path]).expect("config/grsim.toml loads")
}

#[test]
fn the_grsim_profile_stops_the_ball_where_grsim_does() {
    let params = grsim_config().ball_params();
    for (v0, distance, time) in GRSIM {
        let ball = StraightBall::kicked(&params, Vec2::zeros(), Vec2::new(v0, 0.0));
        let d_err = ball.stop_distance() / distance - 1.0;
        assert!(
            d_err.abs() <= 0.03,
            "{v0} m/s: stops after {:.3} m, grSim {distance} m ({:+.1} %)",
            ball.stop_distance(),
            100.0 * d_err
        );
        // At 1 m/s the table's time is rounded to 0.01 s of a 1 s roll and the slide is short
        // and steep; the distance holds it there.
        if v0 >= 2.0 {
            let t_err = ball.stop_time() / time - 1.0;
            assert!(
                t_err.abs() <= 0.03,
                "{v0} m/s: stops after {:.2} s, grSim {time} s ({:+.1} %)",
                ball.stop_time(),
                100.0 * t_err
            );
        }
    }
}

#[test]
fn our_simulator_rolls_a_ball_put_down_moving_as_grsim_does() {
    let config = grsim_config();
    for (v0, distance, time) in GRSIM {
        let mut w = SimWorld::new(&config, 1);
        for r in &mut w.robots {
            r.present = false;
        }
        // Along the diagonal: 6 m/s rolls 13.2 m, more than the field's length.
        let start = Vec2::new(-5.8, -4.3);
        let dir = Vec2::new(11.6, 8.6).normalize();
        w.teleport_ball(start, dir * v0);
        let t0 = w.time;
        while w.ball.vel.norm() > 0.0 && w.time - t0 < 10.0 {
            w.step();
        }
        let d = (w.ball.pos - start).norm();
        let t = (w.time - t0) as f32;
        let d_err = d / distance - 1.0;
        assert!(
            d_err.abs() <= 0.03,
            "{v0} m/s: our simulator stops it after {d:.3} m, grSim {distance} m ({:+.1} %)",
            100.0 * d_err
        );
        if v0 >= 2.0 {
            let t_err = t / time - 1.0;
            assert!(
                t_err.abs() <= 0.03,
                "{v0} m/s: our simulator stops it after {t:.2} s, grSim {time} s ({:+.1} %)",
                100.0 * t_err
            );
        }
    }
}
