//! The viewer's cost per frame, as `run` pays it while a page is connected: building the frame
//! (world, ball path, our AI's layers with a full feasible set) and serializing it to the JSON
//! message the page gets. Without a page `run` pays nothing (`Viewer::due` is false).
//!
//! `cargo bench --bench view`. The frame comes from a real match: our AI against the baseline
//! in the embedded simulator, taken at the first tick whose feasible set has ≥ 500 members.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::sync::{Arc, Mutex};
use tikitaka::ai::sim_team::SimTeam;
use tikitaka::command::Commands;
use tikitaka::config::{Config, SweepBackend, TeamColor};
use tikitaka::proto::Referee;
use tikitaka::sim::match_runner::MatchRunner;
use tikitaka::sim::team::{self, TeamAi};
use tikitaka::view::frame::AiView;
use tikitaka::view::{ViewFrame, frame_message};
use tikitaka::world::{Frame, World};

type Caught = Arc<Mutex<Option<World>>>;

/// Our team (shared with the bench, which asks it for its layers afterwards), keeping the first
/// world whose layers hold a big feasible set; it stops deciding from then on.
struct Catch {
    team: Arc<Mutex<SimTeam>>,
    caught: Caught,
}

impl TeamAi for Catch {
    fn tick(&mut self, world: &World, referee: &Referee) -> Commands {
        let (Ok(mut team), Ok(mut slot)) = (self.team.lock(), self.caught.lock()) else {
            return Commands::default();
        };
        if slot.is_some() {
            return Commands::default();
        }
        let c = team.tick(world, referee);
        if team
            .view_layers(&FRAME, 1024)
            .is_some_and(|l| l.feasible.len() >= 500)
        {
            *slot = Some(world.clone());
        }
        c
    }
    fn can_place_ball(&self) -> bool {
        true
    }
    fn name(&self) -> &str {
        "ai"
    }
}

/// Blue defends −x in the first half: its normalized frame is the vision frame.
const FRAME: Frame = Frame {
    color: TeamColor::Blue,
    flip: false,
};

fn caught_frame() -> (World, Arc<Mutex<SimTeam>>) {
    let mut config = Config::builtin().expect("built-in config");
    config.pass.backend = SweepBackend::Cpu;
    let caught: Caught = Arc::new(Mutex::new(None));
    let team = Arc::new(Mutex::new(SimTeam::new(TeamColor::Blue, &config)));
    let blue = Box::new(Catch {
        team: team.clone(),
        caught: caught.clone(),
    });
    let yellow = team::create("baseline", TeamColor::Yellow, &config).expect("baseline");
    let mut runner: MatchRunner<std::fs::File> = MatchRunner::new(&config, 1, blue, yellow);
    while runner.world.time < 120.0 && caught.lock().map(|c| c.is_none()).unwrap_or(false) {
        runner.tick().expect("tick");
    }
    let taken = caught.lock().ok().and_then(|mut c| c.take());
    (taken.expect("a feasible set of 500 within 120 s"), team)
}

fn bench(c: &mut Criterion) {
    let (world, team) = caught_frame();
    let team = team.lock().expect("the team");
    let params = Config::builtin().expect("config").ball_params();
    let build = || {
        let mut f = ViewFrame::from_world("run", &world, FRAME, &params);
        f.ai = team.view_layers(&FRAME, 1024);
        f
    };
    let frame = build();
    let layers: &AiView = frame.ai.as_ref().expect("layers");
    let message = frame_message(&frame).expect("serializes");
    println!(
        "view frame: {} robots, {} feasible, {} ball path points; message {} bytes",
        frame.robots.len(),
        layers.feasible.len(),
        frame.ball.as_ref().map_or(0, |b| b.path.len()),
        message.len()
    );
    // In the tick (only while a page is connected, at most `view.rate_hz` a second).
    c.bench_function("view_frame_build", |b| b.iter(|| black_box(build())));
    // On the viewer's thread, once per frame whatever the number of pages.
    c.bench_function("view_frame_serialize", |b| {
        b.iter(|| black_box(frame_message(black_box(&frame)).expect("serializes")))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
