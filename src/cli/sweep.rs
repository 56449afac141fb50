//! `tikitaka sweep` and `tikitaka heatmap feasible`: run the feasible-set sweep on a scene and
//! print what it found and how long it took.

use crate::config::{Config, SweepBackend};
use crate::geometry::Field;
use crate::pass::{Backend, Cacop, Scene, SweepResult, Sweeper, provisional_score};
use anyhow::Context;
use std::path::{Path, PathBuf};

/// Where the scene comes from.
#[derive(Clone, Debug)]
pub enum SceneSource {
    File(PathBuf),
    Random(u64),
}

/// Loads a scene on the configured field.
pub fn load_scene(source: &SceneSource, config: &Config) -> anyhow::Result<Scene> {
    let field = Field::from_config(&config.field);
    match source {
        SceneSource::File(p) => Scene::load(p, field),
        SceneSource::Random(seed) => Ok(Scene::random(*seed, field)),
    }
}

/// Writes the scene as TOML.
pub fn save_scene(source: &SceneSource, out: &Path, config: &Config) -> anyhow::Result<()> {
    let scene = load_scene(source, config)?;
    std::fs::write(out, scene.to_toml()).with_context(|| format!("cannot write {}", out.display()))
}

/// Median and minimum of a list of times.
fn median_min(ms: &mut [f64]) -> (f64, f64) {
    ms.sort_by(|a, b| a.total_cmp(b));
    (ms[ms.len() / 2], ms[0])
}

/// Runs `repeat` sweeps; returns the last result and the per-sweep times (ms).
pub fn timed(
    sweeper: &mut Sweeper,
    scene: &Scene,
    repeat: usize,
) -> anyhow::Result<(SweepResult, Vec<f64>, Vec<f64>)> {
    let mut times = Vec::with_capacity(repeat);
    let mut judge = Vec::with_capacity(repeat);
    let mut last = None;
    for _ in 0..repeat.max(1) {
        let r = sweeper
            .sweep_with_goalie(&scene.world, scene.leader, scene.goalie)
            .context("sweep failed")?;
        times.push(r.timings.total_ms);
        judge.push(r.timings.judge_ms);
        last = Some(r);
    }
    Ok((last.expect("at least one sweep"), times, judge))
}

fn cacop_json(c: &Cacop) -> serde_json::Value {
    serde_json::json!({
        "action": {
            "index": c.action_index,
            "mode": c.action.mode,
            "direction": c.action.dir_index,
            "angle": c.action.angle,
            "speed": c.action.speed,
        },
        "receiver": c.receiver,
        "k": c.k,
        "time": c.time,
        "point": c.point,
        "opponent_k": c.opponent_k,
        "features": c.features,
        "features_array": c.features.to_array(),
        "score": provisional_score(&c.features),
    })
}

/// `tikitaka sweep`.
pub fn sweep(
    source: &SceneSource,
    backend: Option<SweepBackend>,
    repeat: usize,
    compare_reference: bool,
    json: bool,
    config: &Config,
) -> anyhow::Result<()> {
    let scene = load_scene(source, config)?;
    let mut sweeper = Sweeper::with_backend(config, backend.unwrap_or(config.pass.backend));
    let (result, mut times, mut judge) = timed(&mut sweeper, &scene, repeat)?;
    let (median, min) = median_min(&mut times);
    let (judge_median, _) = median_min(&mut judge);
    let reference = if compare_reference && sweeper.backend() != Backend::Reference {
        let mut r = Sweeper::with_backend(config, SweepBackend::Reference);
        let reps = repeat.clamp(1, 3);
        let (res, mut t, _) = timed(&mut r, &scene, reps)?;
        let (m, _) = median_min(&mut t);
        Some((res, m))
    } else {
        None
    };
    let best = result.best(5);
    if json {
        let mut obj = serde_json::json!({
            "backend": result.backend.name(),
            "gpu_unavailable": sweeper.gpu_unavailable,
            "actions": result.outcomes.len(),
            "robots": scene.world.ours.len() + scene.world.theirs.len() - 1,
            "feasible": result.cacops.len(),
            "best": best.iter().map(|c| cacop_json(c)).collect::<Vec<_>>(),
            "median_ms": median,
            "min_ms": min,
            "judge_median_ms": judge_median,
            "repeat": times.len(),
            "digest": result.digest(),
        });
        if let Some((r, m)) = &reference {
            obj["reference_ms"] = serde_json::json!(m);
            obj["reference_digest"] = serde_json::json!(r.digest());
            obj["speedup"] = serde_json::json!(m / median);
            obj["equal_to_reference"] = serde_json::json!(r.digest() == result.digest());
        }
        println!("{}", serde_json::to_string_pretty(&obj)?);
        return Ok(());
    }
    if let Some(why) = &sweeper.gpu_unavailable {
        println!("GPU unavailable: {why}");
    }
    println!(
        "backend {}: {} kicks swept (modes x directions x speeds), {} robots besides the kicker ({} ours, {} theirs), {} feasible passes",
        result.backend.name(),
        result.outcomes.len(),
        scene.world.ours.len() + scene.world.theirs.len() - 1,
        scene.world.ours.len().saturating_sub(1),
        scene.world.theirs.len(),
        result.cacops.len()
    );
    println!(
        "per sweep over {} runs: median {median:.3} ms, min {min:.3} ms",
        times.len()
    );
    println!("digest {}", result.digest());
    if let Some((r, m)) = &reference {
        println!(
            "reference: median {m:.1} ms, digest {} ({}), speedup x{:.0}",
            r.digest(),
            if r.digest() == result.digest() {
                "equal"
            } else {
                "DIFFERENT"
            },
            m / median
        );
    }
    println!(
        "best feasible passes (CACOPs), ranked by the sweep's built-in linear score (the team ranks them with its own scorer):"
    );
    println!(
        "   kick #  mode  direction          speed     receiver      gets it after        at (x, y) m     score"
    );
    for c in best {
        println!(
            "  {:>6}  {:<5} {:>3} ({:>6.1} deg)  {:.2} m/s -> our robot {:>2}  {:.3} s (step {:>3})  ({:>5.2}, {:>5.2})  {:.3}",
            c.action_index,
            format!("{:?}", c.action.mode).to_lowercase(),
            c.action.dir_index,
            c.action.angle.to_degrees(),
            c.action.speed,
            c.receiver,
            c.time,
            c.k,
            c.point[0],
            c.point[1],
            provisional_score(&c.features)
        );
    }
    Ok(())
}

/// `tikitaka heatmap feasible`: the paper's Fig. 5 as a PNG.
pub fn heatmap_feasible(source: &SceneSource, out: &Path, config: &Config) -> anyhow::Result<()> {
    let scene = load_scene(source, config)?;
    let mut sweeper = Sweeper::with_backend(config, SweepBackend::Cpu);
    let result = sweeper
        .sweep_with_goalie(&scene.world, scene.leader, scene.goalie)
        .context("sweep failed")?;
    crate::viz::feasible::draw(&scene, &result, sweeper.config(), out)?;
    println!(
        "wrote {} ({} feasible CACOPs)",
        out.display(),
        result.cacops.len()
    );
    Ok(())
}
