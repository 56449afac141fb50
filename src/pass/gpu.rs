//! The GPU path of the sweep: a wgpu compute pipeline running `shaders/sweep.wgsl`.
//!
//! One invocation per (action, robot) finds that robot's first interception (the shader mirrors
//! `physics::ball`, the sampling of `physics::intercept` and `physics::bangbang::time_2d` step
//! for step, in f32), then one invocation per action keeps the first interceptor of each team
//! (earliest step, ties to the lower id, as [`super::frame::earlier`]).
//!
//! Device, pipelines, buffers and bind groups are created once ([`GpuSweep::new`]) and reused:
//! per frame there is one upload (the frame header and the robots, one buffer) and one readback
//! (two hits per action). The action grid is uploaded again only when it changes.
//!
//! The hit point is not read back: the CPU evaluates the same ball model at the sample index the
//! GPU reports, so a hit with the reference's (id, k) also has the reference's point, bit for bit.
//!
//! f32 on a GPU may round differently from the CPU (fused multiply-add, division and square root
//! accuracy), so a decision T_k ≤ k·Δt within rounding of a tie can go the other way: results
//! equal the reference except at such near-ties (`tests/sweep_gpu.rs` counts them).

use super::frame::{Frame, Hit, KickedBall, Outcome};
use super::grid::{Action, ActionGrid};
use super::scene::Team;
use crate::config::{Config, KickMode};
use crate::physics::intercept::MAX_SAMPLES;
use crate::physics::{BallParams, ChipBall, StraightBall};
use anyhow::{Context, anyhow, bail};
use bytemuck::{Pod, Zeroable};
use std::sync::mpsc;

/// The shader source (compiled at run time by wgpu).
pub const SHADER: &str = include_str!("../../shaders/sweep.wgsl");

const WORKGROUP: u32 = 64;
/// A sweep that takes longer than this is abandoned (the Sweeper answers from the CPU).
const POLL_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(10);
/// "No robot" in the per-action output.
const NONE: u32 = u32::MAX;

/// `Params` of the shader (96 bytes, same field order).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
struct Params {
    origin: [f32; 2],
    dt: f32,
    half_length: f32,
    half_width: f32,
    robot_height: f32,
    n_actions: u32,
    n_robots: u32,
    acc_slide: f32,
    acc_roll: f32,
    k_switch: f32,
    stop_speed: f32,
    chip_cos: f32,
    chip_sin: f32,
    damping_z: f32,
    damping_xy_first_hop: f32,
    damping_xy_other_hops: f32,
    min_hop_height: f32,
    gravity: f32,
    stride_intercept: u32,
    stride_reduce: u32,
    sample_cap: u32,
    pad: [u32; 2],
}

/// `Robot` of the shader (32 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
struct GpuRobot {
    pos: [f32; 2],
    vel: [f32; 2],
    vmax: f32,
    amax: f32,
    id: u32,
    team: u32,
}

/// `Action` of the shader (16 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
struct GpuAction {
    mode: u32,
    speed: f32,
    dir: [f32; 2],
}

impl GpuAction {
    fn of(a: &Action) -> Self {
        Self {
            mode: match a.mode {
                KickMode::Flat => 0,
                KickMode::Chip => 1,
            },
            speed: a.speed,
            dir: [a.dir.x, a.dir.y],
        }
    }
}

/// One robot's result for one action, as the GPU found it (for tests and analysis).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RobotStep {
    /// Its first interception: step k, at sample `sample` (k on the path; the last sample when
    /// it gets the ball at rest).
    Hit { k: u32, sample: u32 },
    /// It never gets the ball inside the field.
    Miss,
    /// Given up once its step could no longer beat its team's best (so it does not win).
    Pruned,
}

/// Buffers sized for a number of actions and robots, with their bind groups.
struct Buffers {
    actions_cap: usize,
    robots_cap: usize,
    frame: wgpu::Buffer,
    actions: wgpu::Buffer,
    per_robot: wgpu::Buffer,
    per_action: wgpu::Buffer,
    /// Per action and team, the best step so far (zeroed before every frame).
    team_best: wgpu::Buffer,
    /// Samples per action the samples buffer holds.
    sample_cap: usize,
    /// The ball samples and per-action path ends: only the shaders touch them (the bind groups
    /// use them; kept here to show what the buffers are).
    _samples: wgpu::Buffer,
    _paths: wgpu::Buffer,
    readback: wgpu::Buffer,
    /// Created on first use by [`GpuSweep::robot_steps`].
    per_robot_readback: Option<wgpu::Buffer>,
    bind_sample: wgpu::BindGroup,
    bind_intercept: wgpu::BindGroup,
    bind_reduce: wgpu::BindGroup,
}

/// The GPU sweep: device, pipelines and buffers, reused from frame to frame.
pub struct GpuSweep {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter: String,
    software: bool,
    sample: wgpu::ComputePipeline,
    intercept: wgpu::ComputePipeline,
    reduce: wgpu::ComputePipeline,
    buffers: Buffers,
    /// The actions now in the action buffer.
    uploaded: Vec<GpuAction>,
    /// Staging for the per-frame upload (kept to avoid an allocation per frame).
    staging: Vec<u8>,
    /// GPU robot slot → index into `Frame::robots`: robots are uploaded nearest to the kick
    /// point first, so the likely first interceptors finish early and the others stop sooner.
    order: Vec<usize>,
}

/// A 2D dispatch of `invocations` in workgroups of [`WORKGROUP`]: (x groups, y groups, the
/// invocations per row the shader needs to rebuild the linear index).
fn dispatch_size(invocations: usize, max_per_dim: u32) -> (u32, u32, u32) {
    let groups = invocations.div_ceil(WORKGROUP as usize).max(1) as u64;
    let gx = groups.min(max_per_dim as u64).max(1);
    let gy = groups.div_ceil(gx);
    (gx as u32, gy as u32, gx as u32 * WORKGROUP)
}

impl GpuSweep {
    /// Finds an adapter (any type: a software Vulkan such as lavapipe counts), creates the
    /// device, compiles the shader and creates the buffers for `grid` and `[pass] max_robots`.
    /// Errors when no adapter exists (headless machines) or the device refuses the pipeline.
    pub fn new(config: &Config, grid: &ActionGrid) -> anyhow::Result<Self> {
        // Every backend wgpu was built with, unless WGPU_BACKEND narrows it (e.g. `vulkan`).
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let mut adapter = None;
        let mut why = Vec::new();
        for fallback in [false, true] {
            match pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: fallback,
                ..Default::default()
            })) {
                Ok(a) => {
                    adapter = Some(a);
                    break;
                }
                Err(e) => why.push(format!("force_fallback_adapter {fallback}: {e}")),
            }
        }
        let adapter =
            adapter.ok_or_else(|| anyhow!("no GPU adapter found ({})", why.join("; ")))?;
        let info = adapter.get_info();
        let adapter_name = format!("{} ({:?}, {:?})", info.name, info.device_type, info.backend);
        let limits = wgpu::Limits::default().using_resolution(adapter.limits());
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("tikitaka sweep"),
            required_features: wgpu::Features::empty(),
            required_limits: limits,
            ..Default::default()
        }))
        .with_context(|| format!("adapter {adapter_name} refused a device"))?;

        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("sweep.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let pipeline = |entry: &str| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: None,
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        let sample = pipeline("sample_main");
        let intercept = pipeline("intercept_main");
        let reduce = pipeline("reduce_main");
        if let Some(e) = pollster::block_on(scope.pop()) {
            bail!("shaders/sweep.wgsl rejected by {adapter_name}: {e}");
        }
        let pipelines = [&sample, &intercept, &reduce];
        let robots = config.pass.max_robots as usize;
        let cap = sample_cap(&config.ball_params(), config.pass.dt, grid.actions());
        let buffers = Self::create_buffers(&device, pipelines, grid.len(), robots, cap);
        let mut s = Self {
            device,
            queue,
            adapter: adapter_name,
            software: info.device_type == wgpu::DeviceType::Cpu,
            sample,
            intercept,
            reduce,
            buffers,
            uploaded: Vec::new(),
            staging: Vec::new(),
            order: Vec::new(),
        };
        s.upload_actions(grid.actions());
        Ok(s)
    }

    /// The adapter in use: name, device type, backend.
    pub fn adapter(&self) -> &str {
        &self.adapter
    }

    /// Whether the adapter is a software renderer on the CPU (lavapipe, WARP, SwiftShader):
    /// correct, but slower than the CPU fast path, so `auto` does not pick it.
    pub fn is_software(&self) -> bool {
        self.software
    }

    fn create_buffers(
        device: &wgpu::Device,
        [sample, intercept, reduce]: [&wgpu::ComputePipeline; 3],
        actions: usize,
        robots: usize,
        cap: usize,
    ) -> Buffers {
        let (na, nr, cap) = (actions.max(1), robots.max(1), cap.max(1));
        let storage = |label, size: usize, extra| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size as u64,
                usage: wgpu::BufferUsages::STORAGE | extra,
                mapped_at_creation: false,
            })
        };
        let frame = storage(
            "sweep frame",
            size_of::<Params>() + nr * size_of::<GpuRobot>(),
            wgpu::BufferUsages::COPY_DST,
        );
        let actions_buf = storage(
            "sweep actions",
            na * size_of::<GpuAction>(),
            wgpu::BufferUsages::COPY_DST,
        );
        let per_robot = storage(
            "sweep per robot",
            na * nr * 16,
            wgpu::BufferUsages::COPY_SRC,
        );
        let per_action = storage("sweep per action", na * 32, wgpu::BufferUsages::COPY_SRC);
        let team_best = storage("sweep team best", na * 8, wgpu::BufferUsages::COPY_DST);
        let samples = storage("sweep samples", na * cap * 16, wgpu::BufferUsages::empty());
        let paths = storage("sweep paths", na * 16, wgpu::BufferUsages::empty());
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("sweep readback"),
            size: (na * 32) as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let entries = [
            frame.as_entire_binding(),
            actions_buf.as_entire_binding(),
            per_robot.as_entire_binding(),
            per_action.as_entire_binding(),
            team_best.as_entire_binding(),
            samples.as_entire_binding(),
            paths.as_entire_binding(),
        ];
        // Automatic layouts only hold the bindings an entry point uses.
        let bind = |p: &wgpu::ComputePipeline, used: &[u32]| {
            let e: Vec<wgpu::BindGroupEntry> = used
                .iter()
                .map(|&b| wgpu::BindGroupEntry {
                    binding: b,
                    resource: entries[b as usize].clone(),
                })
                .collect();
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout: &p.get_bind_group_layout(0),
                entries: &e,
            })
        };
        let bind_sample = bind(sample, &[0, 1, 5, 6]);
        let bind_intercept = bind(intercept, &[0, 1, 2, 4, 5, 6]);
        let bind_reduce = bind(reduce, &[0, 2, 3, 6]);
        Buffers {
            actions_cap: na,
            robots_cap: nr,
            frame,
            actions: actions_buf,
            per_robot,
            per_action,
            team_best,
            sample_cap: cap,
            _samples: samples,
            _paths: paths,
            readback,
            per_robot_readback: None,
            bind_sample,
            bind_intercept,
            bind_reduce,
        }
    }

    /// Makes room for `actions` × `robots` and `cap` samples per action (only grows; normally
    /// never: the grid, the robot limit and the ball model are fixed).
    fn ensure_capacity(&mut self, actions: usize, robots: usize, cap: usize) {
        let b = &self.buffers;
        if actions <= b.actions_cap && robots <= b.robots_cap && cap <= b.sample_cap {
            return;
        }
        let (na, nr) = (actions.max(b.actions_cap), robots.max(b.robots_cap));
        let cap = cap.max(b.sample_cap);
        let pipelines = [&self.sample, &self.intercept, &self.reduce];
        self.buffers = Self::create_buffers(&self.device, pipelines, na, nr, cap);
        self.uploaded.clear();
    }

    fn upload_actions(&mut self, actions: &[Action]) {
        let a: Vec<GpuAction> = actions.iter().map(GpuAction::of).collect();
        if a != self.uploaded {
            self.ensure_capacity(a.len(), 0, 0);
            self.queue
                .write_buffer(&self.buffers.actions, 0, bytemuck::cast_slice(&a));
            self.uploaded = a;
        }
    }

    /// Uploads the frame, runs both kernels and reads back the per-action hits (and, when
    /// `with_robots`, every robot's step).
    fn run(
        &mut self,
        frame: &Frame,
        actions: &[Action],
        with_robots: bool,
    ) -> anyhow::Result<(Vec<u32>, Vec<u32>)> {
        // Errors of this frame's GPU work come back here instead of wgpu's default panic.
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let invalid = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let n_robots = frame.robots.len();
        let cap = sample_cap(&frame.ball, frame.dt, actions);
        self.ensure_capacity(actions.len(), n_robots, cap);
        self.upload_actions(actions);
        let max_dim = self.device.limits().max_compute_workgroups_per_dimension;
        let inter = dispatch_size(actions.len() * n_robots, max_dim);
        let red = dispatch_size(actions.len(), max_dim);
        let angle = frame.ball.chip.angle_deg.to_radians();
        let b = &frame.ball;
        let params = Params {
            origin: [frame.origin.x, frame.origin.y],
            dt: frame.dt,
            half_length: frame.bounds.half_length,
            half_width: frame.bounds.half_width,
            robot_height: frame.robot_height,
            n_actions: actions.len() as u32,
            n_robots: n_robots as u32,
            acc_slide: b.acc_slide,
            acc_roll: b.acc_roll,
            k_switch: b.k_switch,
            stop_speed: b.stop_speed,
            chip_cos: angle.cos(),
            chip_sin: angle.sin(),
            damping_z: b.chip.damping_z,
            damping_xy_first_hop: b.chip.damping_xy_first_hop,
            damping_xy_other_hops: b.chip.damping_xy_other_hops,
            min_hop_height: b.chip.min_hop_height,
            gravity: b.chip.gravity,
            stride_intercept: inter.2,
            stride_reduce: red.2,
            sample_cap: self.buffers.sample_cap as u32,
            pad: [0; 2],
        };
        self.staging.clear();
        self.staging.extend_from_slice(bytemuck::bytes_of(&params));
        self.order.clear();
        self.order.extend(0..n_robots);
        let d2 = |i: usize| (frame.robots[i].pos - frame.origin).norm_squared();
        self.order
            .sort_by(|&a, &b| d2(a).total_cmp(&d2(b)).then(a.cmp(&b)));
        for &i in &self.order {
            let r = &frame.robots[i];
            let g = GpuRobot {
                pos: [r.pos.x, r.pos.y],
                vel: [r.vel.x, r.vel.y],
                vmax: r.vmax,
                amax: r.amax,
                id: r.id,
                team: match r.team {
                    Team::Ours => 0,
                    Team::Theirs => 1,
                },
            };
            self.staging.extend_from_slice(bytemuck::bytes_of(&g));
        }
        if n_robots == 0 {
            self.staging
                .extend_from_slice(bytemuck::bytes_of(&GpuRobot::default()));
        }
        let bufs = &mut self.buffers;
        self.queue.write_buffer(&bufs.frame, 0, &self.staging);

        let out_bytes = (actions.len() * 32) as u64;
        let robot_bytes = (actions.len() * n_robots * 16) as u64;
        if with_robots && bufs.per_robot_readback.is_none() {
            bufs.per_robot_readback = Some(self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("sweep per robot readback"),
                size: bufs.per_robot.size(),
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        let mut enc = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
        if !actions.is_empty() {
            enc.clear_buffer(&bufs.team_best, 0, Some((actions.len() * 8) as u64));
            // One pass per kernel: each reads what the one before wrote.
            {
                let mut pass = enc.begin_compute_pass(&Default::default());
                pass.set_pipeline(&self.sample);
                pass.set_bind_group(0, &bufs.bind_sample, &[]);
                pass.dispatch_workgroups(red.0, red.1, 1);
            }
            {
                let mut pass = enc.begin_compute_pass(&Default::default());
                pass.set_pipeline(&self.intercept);
                pass.set_bind_group(0, &bufs.bind_intercept, &[]);
                pass.dispatch_workgroups(inter.0, inter.1, 1);
            }
            {
                let mut pass = enc.begin_compute_pass(&Default::default());
                pass.set_pipeline(&self.reduce);
                pass.set_bind_group(0, &bufs.bind_reduce, &[]);
                pass.dispatch_workgroups(red.0, red.1, 1);
            }
            enc.copy_buffer_to_buffer(&bufs.per_action, 0, &bufs.readback, 0, out_bytes);
            if with_robots && robot_bytes > 0 {
                let rb = bufs.per_robot_readback.as_ref().expect("created above");
                enc.copy_buffer_to_buffer(&bufs.per_robot, 0, rb, 0, robot_bytes);
            }
        }
        self.queue.submit([enc.finish()]);
        for (what, scope) in [("invalid", invalid), ("out of memory", oom)] {
            if let Some(e) = pollster::block_on(scope.pop()) {
                bail!("GPU sweep {what} on {}: {e}", self.adapter);
            }
        }
        if actions.is_empty() {
            return Ok((Vec::new(), Vec::new()));
        }
        let per_action = read_back(&self.device, &bufs.readback, out_bytes)?;
        if let Some(i) = per_action.chunks_exact(8).position(|w| w[6] != 0) {
            bail!(
                "action {i}: ball path longer than the {} samples reserved",
                bufs.sample_cap
            );
        }
        let per_robot = match (&bufs.per_robot_readback, with_robots && robot_bytes > 0) {
            (Some(rb), true) => read_back(&self.device, rb, robot_bytes)?,
            _ => Vec::new(),
        };
        Ok((per_action, per_robot))
    }

    /// The outcome of every action, in grid order.
    pub fn outcomes(&mut self, frame: &Frame, actions: &[Action]) -> anyhow::Result<Vec<Outcome>> {
        let (per_action, _) = self.run(frame, actions, false)?;
        Ok(decode(frame, actions, &per_action, &self.order))
    }

    /// The outcomes and, per action and robot (frame order), the step the GPU found for that
    /// robot. For tests and analysis; costs a second readback.
    pub fn outcomes_and_robot_steps(
        &mut self,
        frame: &Frame,
        actions: &[Action],
    ) -> anyhow::Result<(Vec<Outcome>, Vec<RobotStep>)> {
        let (per_action, per_robot) = self.run(frame, actions, true)?;
        let nr = frame.robots.len();
        let mut steps = vec![RobotStep::Miss; actions.len() * nr];
        for (slot, h) in per_robot.chunks_exact(4).enumerate() {
            let (a, r) = (slot / nr, self.order[slot % nr]);
            steps[a * nr + r] = match h[0] {
                1 => RobotStep::Hit {
                    k: h[1],
                    sample: h[2],
                },
                2 => RobotStep::Pruned,
                _ => RobotStep::Miss,
            };
        }
        Ok((decode(frame, actions, &per_action, &self.order), steps))
    }
}

/// Samples per action the buffer must hold: the longest path of `actions` (the stop time does
/// not depend on where the ball starts), plus a margin for rounding; at most
/// `physics::intercept::MAX_SAMPLES`. A path cut by the cap is reported, never used.
fn sample_cap(ball: &BallParams, dt: f32, actions: &[Action]) -> usize {
    if !(dt > 0.0 && dt.is_finite()) {
        return 1;
    }
    let origin = crate::geometry::Vec2::zeros();
    let longest = actions
        .iter()
        .map(|a| match a.mode {
            KickMode::Flat => StraightBall::kicked(ball, origin, a.dir * a.speed).stop_time(),
            KickMode::Chip => ChipBall::kicked(ball, origin, a.dir, a.speed).stop_time(),
        })
        .fold(0.0f32, f32::max);
    let steps = (longest / dt).ceil();
    if steps.is_finite() && steps < MAX_SAMPLES as f32 {
        (steps as usize + 3).min(MAX_SAMPLES)
    } else {
        MAX_SAMPLES
    }
}

/// Maps `buf` and copies its first `bytes` out as u32.
fn read_back(device: &wgpu::Device, buf: &wgpu::Buffer, bytes: u64) -> anyhow::Result<Vec<u32>> {
    let slice = buf.slice(..bytes);
    let (tx, rx) = mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: Some(POLL_TIMEOUT),
        })
        .context("waiting for the GPU sweep")?;
    rx.recv()
        .context("GPU readback never completed")?
        .context("mapping the GPU readback buffer")?;
    let out = {
        let view = slice
            .get_mapped_range()
            .context("reading the GPU readback")?;
        bytemuck::cast_slice::<u8, u32>(&view).to_vec()
    };
    buf.unmap();
    Ok(out)
}

/// Per action 8 u32 (ours: robot slot, k, sample; theirs: robot slot, k, sample; 2 unused)
/// into outcomes (`order`: slot → frame robot); the point is the CPU's own ball model at the reported sample.
fn decode(frame: &Frame, actions: &[Action], per_action: &[u32], order: &[usize]) -> Vec<Outcome> {
    actions
        .iter()
        .zip(per_action.chunks_exact(8))
        .map(|(a, w)| {
            let ball = frame.ball_of(a);
            let hit = |r: u32, k: u32, sample: u32| {
                let i = *order.get(r as usize).filter(|_| r != NONE)?;
                let robot = &frame.robots[i];
                Some(Hit {
                    id: robot.id,
                    k,
                    point: position(&ball, sample as f32 * frame.dt.max(0.0)),
                })
            };
            Outcome {
                ours: hit(w[0], w[1], w[2]),
                theirs: hit(w[3], w[4], w[5]),
            }
        })
        .collect()
}

/// The ball's ground position at `t`, exactly as the samples of `Frame::sample` compute it.
fn position(ball: &KickedBall, t: f32) -> crate::geometry::Vec2 {
    match ball {
        KickedBall::Flat(b) => b.pos(t),
        KickedBall::Chip(b) => b.pos3(t).0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_match_the_shader() {
        assert_eq!(size_of::<Params>(), 96);
        assert_eq!(size_of::<GpuRobot>(), 32);
        assert_eq!(size_of::<GpuAction>(), 16);
    }

    #[test]
    fn sample_cap_holds_every_path_of_the_grid() {
        let c = Config::default();
        let grid = ActionGrid::from_config(&c);
        let ball = c.ball_params();
        let cap = sample_cap(&ball, c.pass.dt, grid.actions());
        // The flat 6.5 m/s kick rolls for about 6.8 s: about 410 samples at 60 Hz.
        assert!((400..=440).contains(&cap), "{cap}");
        let bounds = crate::physics::FieldBounds {
            half_length: 100.0,
            half_width: 100.0,
        };
        let mut out = Vec::new();
        for a in grid.actions() {
            let o = crate::geometry::Vec2::new(-3.0, 1.0);
            match a.mode {
                KickMode::Flat => crate::physics::sample_straight(
                    &StraightBall::kicked(&ball, o, a.dir * a.speed),
                    c.pass.dt,
                    &bounds,
                    &mut out,
                ),
                KickMode::Chip => crate::physics::sample_chip(
                    &ChipBall::kicked(&ball, o, a.dir, a.speed),
                    c.pass.dt,
                    &bounds,
                    c.robot.height,
                    &mut out,
                ),
            }
            assert!(out.len() <= cap, "{a:?}: {} samples", out.len());
        }
        assert_eq!(sample_cap(&ball, 0.0, grid.actions()), 1);
    }

    #[test]
    fn dispatch_covers_every_invocation() {
        for n in [1usize, 63, 64, 65, 4096 * 24, 65535 * 64 + 1, 10_000_000] {
            let (x, y, stride) = dispatch_size(n, 65535);
            assert!(x <= 65535 && y <= 65535);
            assert_eq!(stride, x * WORKGROUP);
            assert!((x as u64 * y as u64 * WORKGROUP as u64) >= n as u64, "{n}");
        }
    }
}
