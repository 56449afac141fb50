//! The `tikitaka` command line: one binary for the live team, the embedded simulator, the
//! tools that read league files, and the measurements. Each subcommand's handler lives in
//! `tikitaka::cli::*` (or `tikitaka::live`); this file only parses and dispatches.

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use tikitaka::config::Config;

#[derive(Parser)]
#[command(
    name = "tikitaka",
    version,
    about = "RoboCup SSL team AI (feasible collaborative behaviour sets)"
)]
struct Cli {
    /// Config files layered over config/default.toml, in order.
    #[arg(long, global = true)]
    config: Vec<PathBuf>,
    /// Serve the web viewer at this address (run, sim, match --realtime, referee, view)
    /// [config: view.addr, default 127.0.0.1:8084].
    #[arg(long, global = true, value_name = "ADDR:PORT")]
    view: Option<std::net::SocketAddr>,
    /// No web viewer [config: view.enabled].
    #[arg(long, global = true, conflicts_with = "view")]
    no_view: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The live team: vision and referee in, commands out over the configured radio.
    Run {
        /// Stop after this many seconds (default: until Ctrl-C).
        #[arg(long)]
        seconds: Option<f64>,
        /// Our colour, overriding `team.color`.
        #[arg(long)]
        color: Option<tikitaka::config::TeamColor>,
        /// The AI to play, overriding `team.ai`: "ai" (ours), or a sparring team to practise
        /// against ("baseline", "press", "zone", "idle").
        #[arg(long)]
        ai: Option<String>,
        /// Interface to join vision and referee on [config: network.interface, default
        /// 127.0.0.1: this machine only; a field needs its network's interface address].
        #[arg(long, value_name = "IP")]
        interface: Option<std::net::Ipv4Addr>,
    },
    /// Play a whole match and print the result: in the embedded simulator (fast), or over the
    /// network in real time (`--simulator sim|grsim`).
    Match(tikitaka::cli::match_::MatchArgs),
    /// Run the embedded simulator as a grSim-compatible network server.
    Sim(tikitaka::cli::sim::SimArgs),
    /// Our game controller over the network (grSim or `sim --no-referee`): referee packets,
    /// goals, outs, ball placement by replacement, fouls; prints the score at the end.
    Referee(tikitaka::cli::referee::RefereeArgs),
    /// Measure a grSim-compatible simulator over the network (grSim or `sim --no-referee`):
    /// a ball put down moving at 1/2/4/6 m/s, a robot at 1 and 6 m/s, flat kicks, a chip.
    Probe(tikitaka::cli::probe::ProbeArgs),
    /// Hold `run` against the embedded simulator for a long time with a referee cycling
    /// through every command: memory growth, worst tick, robots left without commands.
    Soak(tikitaka::cli::soak::SoakArgs),
    /// A million random, torn and bit-flipped datagrams through the live receive path
    /// (loopback only): packets/s, bad-packet count, valid vision still tracked.
    Flood(tikitaka::cli::flood::FloodArgs),
    /// Print the effective configuration (defaults with --config files layered over them).
    Config,
    /// Inspect, record, replay and dump SSL log files.
    #[command(subcommand)]
    Log(tikitaka::cli::log::LogCommand),
    /// Inspect raw captures (u64 LE ns, u32 LE length, payload).
    #[command(subcommand)]
    Capture(tikitaka::cli::log::CaptureCommand),
    /// Run the tracker over an SSL log or raw capture: merged frames and kicks (SI units).
    Track {
        file: PathBuf,
        /// JSON lines (keys in docs/world.md) instead of text.
        #[arg(long)]
        json: bool,
        /// Our normalized frame (our goal at -x) instead of the vision frame.
        #[arg(long)]
        normalized: bool,
    },
    /// The feasible collaborative behaviour set of one scene: size, best CACOPs, time per sweep.
    Sweep(SweepArgs),
    /// Ball and interception models: `model ball`, `model intercept`.
    Model(tikitaka::cli::model::ModelArgs),
    /// Pictures: `heatmap intercept` (the paper's Fig. 2/3), `heatmap feasible` (Fig. 5), `heatmap passscore` (Fig. 6).
    Heatmap(tikitaka::cli::heatmap::HeatmapArgs),
    /// Train the pass scorer (deep Q-learning in self-play, or offline from SSL logs).
    #[command(subcommand)]
    Train(tikitaka::cli::train::TrainCommand),
    /// Play an SSL log file (.log or .log.gz) in the web viewer: timeline of goals, fouls,
    /// kicks and referee commands, seek, speed ×0.25…×8; our own logs show the AI's layers.
    View { file: PathBuf },
    /// Experiments: `eval 4v4` (the paper's passing test), `eval passscore` (Fig. 6), `eval match` (MLP vs linear scorer), `eval ladder` (vs the sparring teams).
    #[command(subcommand)]
    Eval(tikitaka::cli::eval::EvalCommand),
}

#[derive(clap::Args)]
struct SceneArgs {
    /// Scene file (TOML: ball, leader, robots).
    #[arg(long, conflicts_with = "random", required_unless_present = "random")]
    scene: Option<PathBuf>,
    /// A reproducible random 11 v 11 scene.
    #[arg(long)]
    random: Option<u64>,
}

impl SceneArgs {
    fn source(&self) -> tikitaka::cli::sweep::SceneSource {
        use tikitaka::cli::sweep::SceneSource;
        match (&self.scene, self.random) {
            (Some(p), _) => SceneSource::File(p.clone()),
            (None, seed) => SceneSource::Random(seed.unwrap_or(0)),
        }
    }
}

#[derive(clap::Args)]
struct SweepArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Backend (default: config pass.backend).
    #[arg(long, value_parser = ["auto", "cpu", "gpu", "reference"])]
    backend: Option<String>,
    /// Sweeps to time.
    #[arg(long, default_value_t = 1)]
    repeat: usize,
    /// Also run the reference on the same scene and print the speed ratio.
    #[arg(long)]
    compare_reference: bool,
    /// One JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Also write the scene as TOML to this file (e.g. to keep a --random scene).
    #[arg(long)]
    save_scene: Option<PathBuf>,
}

fn main() -> ExitCode {
    use std::io::IsTerminal;
    ensure_runtime_dir();
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .with_writer(std::io::stderr)
        // Colour codes only where a person reads them: a log file keeps plain text.
        .with_ansi(std::io::stderr().is_terminal())
        .init();
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// Mesa's Vulkan loader prints "error: XDG_RUNTIME_DIR is invalid or not set" on every adapter
/// probe when the variable is missing (a service, a container, CI). The message is harmless but
/// reads like a failure, so give the process a private runtime directory before any probe.
fn ensure_runtime_dir() {
    let valid = std::env::var_os("XDG_RUNTIME_DIR")
        .map(PathBuf::from)
        .is_some_and(|d| d.is_dir());
    if valid {
        return;
    }
    let dir = std::env::temp_dir().join(format!("tikitaka-runtime-{}", user_id()));
    if std::fs::create_dir_all(&dir).is_ok() {
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
        }
        // SAFETY: called first thing in main, before any other thread exists.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
    }
}

/// The user's id from /proc (no libc call), so two users get two directories.
fn user_id() -> String {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("Uid:"))
                .and_then(|l| l.split_whitespace().nth(1).map(str::to_owned))
        })
        .unwrap_or_else(|| "user".to_owned())
}

fn run(cli: Cli) -> anyhow::Result<()> {
    let mut config = Config::load(&cli.config)?;
    if let Some(addr) = cli.view {
        config.view.enabled = true;
        config.view.addr = addr;
    }
    if cli.no_view {
        config.view.enabled = false;
    }
    match cli.command {
        Command::Run {
            seconds,
            color,
            ai,
            interface,
        } => {
            if let Some(c) = color {
                config.team.color = c;
            }
            if let Some(ai) = ai {
                config.team.ai = ai;
            }
            if let Some(i) = interface {
                config.network.interface = i;
            }
            let runtime = tokio::runtime::Builder::new_multi_thread()
                .enable_all()
                .build()?;
            runtime.block_on(async {
                tokio::select! {
                    r = tikitaka::live::run(config, seconds) => r,
                    _ = tokio::signal::ctrl_c() => Ok(()),
                }
            })?
        }
        Command::Match(a) => tikitaka::cli::match_::run(&a, &config)?,
        Command::Sim(a) => tikitaka::cli::sim::run(&a, &config)?,
        Command::Referee(a) => tikitaka::cli::referee::run(&a, &config)?,
        Command::Probe(a) => tikitaka::cli::probe::run(&a, &config)?,
        Command::Soak(a) => tikitaka::cli::soak::run(&a, &config)?,
        Command::Flood(a) => tikitaka::cli::flood::run(&a, &config)?,
        Command::Config => print!("{config}"),
        Command::Log(c) => tikitaka::cli::log::run(c, &config)?,
        Command::Capture(c) => tikitaka::cli::log::run_capture(c)?,
        Command::Track {
            file,
            json,
            normalized,
        } => tikitaka::cli::track::run(&file, json, normalized, &config)?,
        Command::Sweep(a) => {
            use tikitaka::config::SweepBackend as B;
            let backend = a.backend.as_deref().map(|b| match b {
                "cpu" => B::Cpu,
                "gpu" => B::Gpu,
                "reference" => B::Reference,
                _ => B::Auto,
            });
            if let Some(p) = &a.save_scene {
                tikitaka::cli::sweep::save_scene(&a.scene.source(), p, &config)?;
            }
            tikitaka::cli::sweep::sweep(
                &a.scene.source(),
                backend,
                a.repeat,
                a.compare_reference,
                a.json,
                &config,
            )?
        }
        Command::Model(a) => tikitaka::cli::model::run(&a)?,
        Command::Heatmap(a) => tikitaka::cli::heatmap::run(&a, &config)?,
        Command::Train(c) => tikitaka::cli::train::run(c, &config)?,
        Command::Eval(c) => tikitaka::cli::eval::run(c, &config)?,
        Command::View { file } => tikitaka::view::player::serve(&file, &config)?,
    }
    Ok(())
}
