// tikitaka viewer: draws the frames the binary streams over /ws (see src/view/).
// Coordinates in frames are metres in the vision frame; the view may turn the field by π so
// that the team whose AI layers are shown defends the left.
'use strict';

const COLORS = {
  grass: '#2e6b34', line: '#f2f2f2', blue: '#2f7bff', yellow: '#ffd400', ball: '#ff8a00',
  decision: '#ff3df2', target: '#e8e8e8', designated: '#00e5ff',
};
// The feasible set's score 0 (worst) … 1 (best); the server sends its scale (view::style) in
// its first message, so the page and the PNG figures colour alike.
let SCALE = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
const ROBOT_RADIUS = 0.09;
const BALL_RADIUS = 0.0215;

const state = {
  frame: null, playback: null, hello: null, mode: 'live', dirty: false, frames: 0,
  layers: { velocities: true, ballPath: true, feasible: true, decision: true, roles: true,
    ids: true, referee: true },
  ourGoalLeft: true,
  view: { scale: 1, cx: 0, cy: 0, flip: false },
  // What the last draw put on the canvas (canvas pixels), for tests and tooltips.
  drawn: { field: false, robots: [], feasible: 0, decision: null },
};

function scoreColor(s) {
  const x = Math.min(1, Math.max(0, s)) * (SCALE.length - 1);
  const i = Math.min(SCALE.length - 2, Math.floor(x));
  const f = x - i;
  const c = SCALE[i].map((v, k) => Math.round(v + (SCALE[i + 1][k] - v) * f));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}

const canvas = document.getElementById('field');
const ctx = canvas.getContext('2d');

function toCanvas(x, y) {
  const v = state.view;
  const s = v.flip ? -1 : 1;
  return [v.cx + s * x * v.scale, v.cy - s * y * v.scale];
}

function fromCanvas(px, py) {
  const v = state.view;
  const s = v.flip ? -1 : 1;
  return [(px - v.cx) / (s * v.scale), -(py - v.cy) / (s * v.scale)];
}

function resize() {
  const dpr = window.devicePixelRatio || 1;
  const r = canvas.getBoundingClientRect();
  canvas.width = Math.max(1, Math.round(r.width * dpr));
  canvas.height = Math.max(1, Math.round(r.height * dpr));
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  const tl = document.getElementById('timeline');
  tl.width = Math.max(1, Math.round(tl.getBoundingClientRect().width));
  state.dirty = true;
}

function layout(field) {
  const r = canvas.getBoundingClientRect();
  const w = field.length + 2 * field.boundary;
  const h = field.width + 2 * field.boundary;
  const margin = 10;
  state.view.scale = Math.max(1e-3, Math.min((r.width - 2 * margin) / w, (r.height - 2 * margin) / h));
  state.view.cx = r.width / 2;
  state.view.cy = r.height / 2;
  state.view.flip = state.ourGoalLeft && state.frame && state.frame.our_goal_x > 0;
}

function line(points, color, width, dash) {
  if (!points || points.length < 2) return;
  ctx.beginPath();
  points.forEach((p, i) => {
    const [x, y] = toCanvas(p[0], p[1]);
    if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
  });
  ctx.strokeStyle = color;
  ctx.lineWidth = width;
  ctx.setLineDash(dash || []);
  ctx.stroke();
  ctx.setLineDash([]);
}

function arrow(from, to, color, width) {
  line([from, to], color, width);
  const [ax, ay] = toCanvas(from[0], from[1]);
  const [bx, by] = toCanvas(to[0], to[1]);
  const a = Math.atan2(by - ay, bx - ax);
  const h = 4 + 2 * width;
  ctx.beginPath();
  ctx.moveTo(bx, by);
  ctx.lineTo(bx - h * Math.cos(a - 0.4), by - h * Math.sin(a - 0.4));
  ctx.lineTo(bx - h * Math.cos(a + 0.4), by - h * Math.sin(a + 0.4));
  ctx.closePath();
  ctx.fillStyle = color;
  ctx.fill();
}

function drawField(f) {
  const r = canvas.getBoundingClientRect();
  ctx.fillStyle = '#1b1f24';
  ctx.fillRect(0, 0, r.width, r.height);
  const hl = f.length / 2, hw = f.width / 2, b = f.boundary;
  const [x0, y0] = toCanvas(-hl - b, hw + b);
  const [x1, y1] = toCanvas(hl + b, -hw - b);
  ctx.fillStyle = COLORS.grass;
  ctx.fillRect(Math.min(x0, x1), Math.min(y0, y1), Math.abs(x1 - x0), Math.abs(y1 - y0));
  // The markings come computed from the geometry (view::style::FieldMarks).
  const marks = f.marks;
  for (const l of marks.lines) line(l, COLORS.line, 1.5);
  for (const g of marks.goals) line(g, '#101010', 3);
  ctx.beginPath();
  const [cx, cy] = toCanvas(0, 0);
  ctx.arc(cx, cy, marks.center_radius * state.view.scale, 0, 2 * Math.PI);
  ctx.strokeStyle = COLORS.line;
  ctx.lineWidth = 1.5;
  ctx.stroke();
  state.drawn.field = true;
}

function drawRobot(r) {
  const [x, y] = toCanvas(r.pos[0], r.pos[1]);
  const rad = Math.max(4, ROBOT_RADIUS * state.view.scale);
  const dir = state.view.flip ? r.dir + Math.PI : r.dir;
  // SSL robots: a circle with a flat front (the kicker).
  const cut = 0.7;
  const a = -dir; // canvas y points down
  ctx.beginPath();
  ctx.arc(x, y, rad, a + cut, a - cut + 2 * Math.PI);
  ctx.closePath();
  ctx.fillStyle = r.team === 'blue' ? COLORS.blue : COLORS.yellow;
  ctx.fill();
  ctx.strokeStyle = '#111';
  ctx.lineWidth = 1;
  ctx.stroke();
  if (state.layers.ids) {
    ctx.fillStyle = r.team === 'blue' ? '#fff' : '#111';
    ctx.font = `bold ${Math.max(8, Math.round(rad * 1.1))}px system-ui, sans-serif`;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.fillText(String(r.id), x, y + 0.5);
  }
  state.drawn.robots.push({ team: r.team, id: r.id, x, y, radius: rad });
}

function drawFeasible(ai) {
  let n = 0;
  // Worst first, so the best lie on top.
  for (let i = ai.feasible.length - 1; i >= 0; i--) {
    const p = ai.feasible[i];
    const [x, y] = toCanvas(p.pos[0], p.pos[1]);
    ctx.fillStyle = scoreColor(p.score);
    if (p.chip) {
      ctx.fillRect(x - 2.5, y - 2.5, 5, 5);
    } else {
      ctx.beginPath();
      ctx.arc(x, y, 2.8, 0, 2 * Math.PI);
      ctx.fill();
    }
    n++;
  }
  state.drawn.feasible = n;
}

function drawDecision(ai) {
  const d = ai.decision;
  if (!d) { state.drawn.decision = null; return; }
  if (d.path && d.path.length > 1) line(d.path, COLORS.decision, 1, [3, 3]);
  if (d.chip && d.path) {
    for (const p of d.path.slice(1, 3)) {
      const [x, y] = toCanvas(p[0], p[1]);
      ctx.beginPath();
      ctx.arc(x, y, 4, 0, 2 * Math.PI);
      ctx.strokeStyle = COLORS.decision;
      ctx.stroke();
    }
  }
  arrow(d.from, d.to, COLORS.decision, 2);
  const [x, y] = toCanvas(d.to[0], d.to[1]);
  ctx.fillStyle = COLORS.decision;
  ctx.font = '12px system-ui, sans-serif';
  ctx.textAlign = 'left';
  ctx.textBaseline = 'bottom';
  const who = d.receiver !== null && d.receiver !== undefined ? ` → ${d.receiver}` : '';
  ctx.fillText(`${d.kind}${who}${d.speed > 0 ? ` ${d.speed.toFixed(1)} m/s` : ''}${d.chip ? ' chip' : ''}`, x + 6, y - 4);
  state.drawn.decision = { kind: d.kind, x, y };
}

function drawRoles(ai, robotsById) {
  for (const r of ai.robots) {
    line(r.path, 'rgba(232,232,232,0.55)', 1, [4, 4]);
    const [tx, ty] = toCanvas(r.target[0], r.target[1]);
    ctx.strokeStyle = COLORS.target;
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(tx - 4, ty - 4); ctx.lineTo(tx + 4, ty + 4);
    ctx.moveTo(tx - 4, ty + 4); ctx.lineTo(tx + 4, ty - 4);
    ctx.stroke();
    const robot = robotsById.get(r.id);
    if (robot) {
      const [x, y] = toCanvas(robot.pos[0], robot.pos[1]);
      ctx.fillStyle = '#f0f0f0';
      ctx.font = '11px system-ui, sans-serif';
      ctx.textAlign = 'center';
      ctx.textBaseline = 'top';
      ctx.fillText(r.role, x, y + Math.max(4, ROBOT_RADIUS * state.view.scale) + 2);
    }
  }
}

function draw() {
  const f = state.frame;
  state.drawn = { field: false, robots: [], feasible: 0, decision: null };
  const r = canvas.getBoundingClientRect();
  if (!f) {
    ctx.fillStyle = '#1b1f24';
    ctx.fillRect(0, 0, r.width, r.height);
    return;
  }
  layout(f.field);
  drawField(f.field);
  const ai = f.ai;
  const ourColor = ai && ai.team;
  if (ai && state.layers.feasible) drawFeasible(ai);
  if (state.layers.referee && f.referee && f.referee.designated) {
    const [x, y] = toCanvas(f.referee.designated[0], f.referee.designated[1]);
    ctx.strokeStyle = COLORS.designated;
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(x, y, 8, 0, 2 * Math.PI);
    ctx.moveTo(x - 11, y); ctx.lineTo(x + 11, y);
    ctx.moveTo(x, y - 11); ctx.lineTo(x, y + 11);
    ctx.stroke();
  }
  if (f.ball && state.layers.ballPath) line(f.ball.path, 'rgba(255,138,0,0.8)', 1.5, [2, 3]);
  const ours = new Map();
  for (const robot of f.robots) {
    if (robot.team === ourColor) ours.set(robot.id, robot);
  }
  if (ai && state.layers.roles) drawRoles(ai, ours);
  for (const robot of f.robots) {
    if (state.layers.velocities) {
      const v = robot.vel;
      if (Math.hypot(v[0], v[1]) > 0.1) {
        arrow(robot.pos, [robot.pos[0] + 0.4 * v[0], robot.pos[1] + 0.4 * v[1]], 'rgba(255,255,255,0.7)', 1);
      }
    }
    drawRobot(robot);
  }
  if (ai && state.layers.decision) drawDecision(ai);
  if (f.ball) {
    const [x, y] = toCanvas(f.ball.pos[0], f.ball.pos[1]);
    const rad = Math.max(4, BALL_RADIUS * state.view.scale) * (1 + Math.min(1, f.ball.z * 2));
    ctx.beginPath();
    ctx.arc(x, y, rad, 0, 2 * Math.PI);
    ctx.fillStyle = COLORS.ball;
    ctx.fill();
    ctx.strokeStyle = '#000';
    ctx.lineWidth = 1;
    ctx.stroke();
  }
}

function text(id, value) {
  const el = document.getElementById(id);
  if (el.textContent !== value) el.textContent = value;
}

function list(id, pairs) {
  const el = document.getElementById(id);
  el.replaceChildren(...pairs.flatMap(([k, v]) => {
    const dt = document.createElement('dt'); dt.textContent = k;
    const dd = document.createElement('dd'); dd.textContent = v;
    return [dt, dd];
  }));
}

function updatePanels() {
  const f = state.frame;
  if (!f) return;
  const ref = f.referee;
  if (ref) {
    text('blue-name', ref.blue); text('yellow-name', ref.yellow);
    text('blue-score', String(ref.blue_score)); text('yellow-score', String(ref.yellow_score));
    text('command', ref.command);
    const left = ref.stage_time_left !== null && ref.stage_time_left !== undefined
      ? ` ${Math.floor(ref.stage_time_left / 60)}:${String(Math.floor(Math.abs(ref.stage_time_left) % 60)).padStart(2, '0')}` : '';
    text('stage', ref.stage + left);
    text('next', ref.next_command ? `next: ${ref.next_command}` : '');
  } else {
    text('command', 'no referee');
  }
  const ai = f.ai;
  list('ai', ai ? [
    ['team', ai.team || '—'], ['situation', ai.situation], ['leader', ai.leader ?? '—'],
    ['decision', ai.decision ? ai.decision.kind + (ai.decision.receiver != null ? ` → ${ai.decision.receiver}` : '') : '—'],
    ['feasible', String(ai.feasible.length)],
  ] : [['layers', 'none in this source']]);
  const time = state.playback ? state.playback.t : f.t;
  list('stats', [['source', f.source], ['time', time.toFixed(2) + ' s'],
    ['frames', String(state.frames)], ...f.stats]);
  const pb = state.playback;
  if (pb) {
    text('clock', `${pb.t.toFixed(1)} / ${pb.duration.toFixed(1)} s`);
    text('play', pb.playing ? 'pause' : 'play');
    drawTimeline();
  }
}

function drawTimeline() {
  const tl = document.getElementById('timeline');
  const c = tl.getContext('2d');
  const w = tl.width, h = tl.height;
  const pb = state.playback;
  const duration = (pb && pb.duration) || (state.hello && state.hello.duration) || 1;
  c.fillStyle = '#1b1f24';
  c.fillRect(0, 0, w, h);
  const marks = { command: ['#4f7fd0', 8], kick: ['#8a8f96', 5], foul: ['#ffa54a', 14], goal: ['#ff5b5b', h] };
  for (const kind of ['kick', 'command', 'foul', 'goal']) {
    const [color, len] = marks[kind];
    c.fillStyle = color;
    for (const e of (state.hello && state.hello.events) || []) {
      if (e.kind !== kind) continue;
      const x = Math.round((e.t / duration) * (w - 1));
      c.fillRect(x, h - len, kind === 'goal' ? 3 : 1, len);
    }
  }
  if (pb) {
    const x = Math.round((pb.t / duration) * (w - 1));
    c.fillStyle = '#fff';
    c.fillRect(x - 1, 0, 2, h);
  }
}

function send(msg) {
  if (state.ws && state.ws.readyState === WebSocket.OPEN) state.ws.send(JSON.stringify(msg));
}

const api = {
  state, toCanvas, fromCanvas, scoreColor,
  seek: (t) => send({ cmd: 'seek', t }),
  play: () => send({ cmd: 'play' }),
  pause: () => send({ cmd: 'pause' }),
  setSpeed: (value) => send({ cmd: 'speed', value }),
};
window.tikitaka = api;

function showEvents(events) {
  const box = document.getElementById('events');
  box.replaceChildren(...events.filter((e) => e.kind === 'goal' || e.kind === 'foul').map((e) => {
    const b = document.createElement('button');
    b.className = e.kind;
    b.textContent = `${e.t.toFixed(1)} s ${e.label}`;
    // A few seconds before, to see it happen.
    b.addEventListener('click', () => api.seek(Math.max(0, e.t - 3)));
    return b;
  }));
}

function connect() {
  const ws = new WebSocket(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`);
  state.ws = ws;
  ws.onopen = () => { text('connection', 'connected'); document.getElementById('connection').className = 'up'; };
  ws.onclose = () => {
    text('connection', 'disconnected, retrying…');
    document.getElementById('connection').className = 'down';
    setTimeout(connect, 1000);
  };
  ws.onmessage = (e) => {
    let m;
    try { m = JSON.parse(e.data); } catch (_) { return; }
    if (m.type === 'hello') {
      state.hello = m;
      if (m.style) {
        const rgb = (c) => `rgb(${c[0]},${c[1]},${c[2]})`;
        SCALE = m.style.scale;
        COLORS.blue = rgb(m.style.blue);
        COLORS.yellow = rgb(m.style.yellow);
        COLORS.ball = rgb(m.style.ball);
        drawScale();
      }
      state.mode = m.mode;
      document.getElementById('player').hidden = m.mode !== 'log';
      if (m.mode === 'log') { showEvents(m.events || []); resize(); }
    } else if (m.type === 'frame') {
      state.frame = m.frame;
      state.playback = m.playback || null;
      state.frames++;
      state.dirty = true;
    }
  };
}

function loop() {
  if (state.dirty) {
    state.dirty = false;
    draw();
    updatePanels();
  }
  requestAnimationFrame(loop);
}

function drawScale() {
  const s = document.getElementById('scale');
  const c = s.getContext('2d');
  for (let x = 0; x < s.width; x++) {
    c.fillStyle = scoreColor(x / (s.width - 1));
    c.fillRect(x, 0, 1, s.height);
  }
}

document.querySelectorAll('input[data-layer]').forEach((el) => {
  el.addEventListener('change', () => { state.layers[el.dataset.layer] = el.checked; state.dirty = true; });
});
document.getElementById('flip').addEventListener('change', (e) => { state.ourGoalLeft = e.target.checked; state.dirty = true; });
document.getElementById('play').addEventListener('click', () => {
  if (state.playback && state.playback.playing) api.pause(); else api.play();
});
document.getElementById('speed').addEventListener('change', (e) => api.setSpeed(Number(e.target.value)));
document.getElementById('timeline').addEventListener('click', (e) => {
  const r = e.target.getBoundingClientRect();
  const duration = (state.playback && state.playback.duration) || 0;
  api.seek(((e.clientX - r.left) / r.width) * duration);
});
window.addEventListener('keydown', (e) => {
  if (state.mode !== 'log' || !state.playback) return;
  if (e.key === ' ') { e.preventDefault(); document.getElementById('play').click(); }
  if (e.key === 'ArrowRight') api.seek(state.playback.t + 5);
  if (e.key === 'ArrowLeft') api.seek(Math.max(0, state.playback.t - 5));
});
window.addEventListener('resize', resize);
if (window.ResizeObserver) new ResizeObserver(resize).observe(document.getElementById('stage-box'));
resize();
drawScale();
connect();
requestAnimationFrame(loop);
