// The episode replay page (docs/replay.md): one or two runs of an episode drawn in 3D on one
// clock, with the overlays and the time-series panels. The data is the JSON the page generator
// embeds (src/report/replay_page.h); this file is bundled with its libraries into one script.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import URDFLoader from 'urdf-loader';
import uPlot from 'uplot';
import uplotCss from 'uplot/dist/uPlot.min.css';

const COLORS = { com: 0x2e7d32, zmp: 0xc62828, cp: 0x1565c0, plan: 0xef6c00, foot: 0x616161, push: 0xd81b60 };
const CSS_COLORS = ['#2e7d32', '#c62828', '#1565c0', '#6a1b9a', '#ef6c00', '#00838f', '#5d4037'];
const PUSH_ARROW_M = 0.25;  // the arrow of the page's strongest push; the others in proportion

/// Series are stored as integers at a per-series scale; null stands for an undefined sample.
function decode(run) {
  const s = {};
  for (const [name, col] of Object.entries(run.series)) {
    const k = col.k;
    s[name] = Float64Array.from(col.v, (v) => (v === null ? NaN : v / k));
  }
  return s;
}

function el(tag, attrs = {}, parent = null) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  if (parent) parent.appendChild(e);
  return e;
}

function disc(radius, color, z) {
  const m = new THREE.Mesh(new THREE.CircleGeometry(radius, 24), new THREE.MeshBasicMaterial({ color }));
  m.position.z = z;
  return m;
}

function pathLine(xs, ys, color, z) {
  const n = xs.length;
  const pos = new Float32Array(3 * n);
  for (let i = 0; i < n; ++i) {
    pos[3 * i] = Number.isFinite(xs[i]) ? xs[i] : xs[Math.max(i - 1, 0)] || 0;
    pos[3 * i + 1] = Number.isFinite(ys[i]) ? ys[i] : ys[Math.max(i - 1, 0)] || 0;
    pos[3 * i + 2] = z;
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  return new THREE.Line(g, new THREE.LineBasicMaterial({ color, transparent: true, opacity: 0.7 }));
}

/// Corners of a sole (the robot spec's foot box about the ankle) at pose (x, y, yaw).
function soleCorners(foot, x, y, yaw) {
  const c = Math.cos(yaw), s = Math.sin(yaw);
  return [[foot.xb, foot.yr], [foot.xf, foot.yr], [foot.xf, foot.yl], [foot.xb, foot.yl]].map(([u, v]) => [
    x + c * u - s * v, y + s * u + c * v]);
}

function convexHull(pts) {
  const p = pts.slice().sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  if (p.length < 3) return p;
  const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  const lower = [], upper = [];
  for (const q of p) {
    while (lower.length >= 2 && cross(lower[lower.length - 2], lower[lower.length - 1], q) <= 0) lower.pop();
    lower.push(q);
  }
  for (const q of p.slice().reverse()) {
    while (upper.length >= 2 && cross(upper[upper.length - 2], upper[upper.length - 1], q) <= 0) upper.pop();
    upper.push(q);
  }
  return lower.slice(0, -1).concat(upper.slice(0, -1));
}

function loopLine(color, maxPoints) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * maxPoints), 3));
  return new THREE.LineLoop(g, new THREE.LineBasicMaterial({ color }));
}

function setLoop(line, pts, z) {
  const a = line.geometry.attributes.position;
  pts.forEach(([x, y], i) => a.setXYZ(i, x, y, z));
  a.needsUpdate = true;
  line.geometry.setDrawRange(0, pts.length);
  line.geometry.computeBoundingSphere();
  line.visible = pts.length > 0;
}

/// One run's 3D view: its scene, robot and overlays, updated to a tick by show(k).
class View {
  constructor(run, foot, parent, pushScale) {
    this.run = run;
    this.pushScale = pushScale;
    this.s = decode(run);
    this.foot = foot;
    this.box = el('div', { class: 'view' }, parent);
    el('div', { class: 'view-label', text: run.label }, this.box);
    this.status = el('div', { class: 'view-status' }, this.box);
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.box.appendChild(this.renderer.domElement);
    this.renderer.domElement.setAttribute('data-run', run.label);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xf4f4f0);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 50);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.render());
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x888877, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(1, -2, 3);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(4, 40, 0xbbbbbb, 0xdddddd);
    grid.rotation.x = Math.PI / 2;
    this.scene.add(grid);
    this.dynamic = new THREE.Group();  // everything that moves with the episode
    this.scene.add(this.dynamic);
    this.buildOverlays();
    if (run.urdf) this.buildUrdf(run); else this.buildPendulum();
    const s = this.s;
    this.home = new THREE.Vector3(s.com_x[0], s.com_y[0], 0.12);
    this.camera.position.set(this.home.x + 0.55, this.home.y - 0.8, 0.45);
    this.controls.target.copy(this.home);
    this.controls.update();
  }

  buildOverlays() {
    const s = this.s, d = this.dynamic;
    this.comPath = pathLine(s.com_x, s.com_y, COLORS.com, 0.002);
    this.cpPath = pathLine(s.cp_x, s.cp_y, COLORS.cp, 0.003);
    this.comDot = disc(0.008, COLORS.com, 0.004);
    this.zmpDot = disc(0.007, COLORS.zmp, 0.005);
    this.cpDot = disc(0.009, COLORS.cp, 0.006);
    this.plan = new THREE.Mesh(new THREE.RingGeometry(0.012, 0.018, 24), new THREE.MeshBasicMaterial({ color: COLORS.plan }));
    this.plan.position.z = 0.004;
    this.support = loopLine(0x000000, 16);
    this.region = loopLine(0x1565c0, 4);
    this.arrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.1, COLORS.push, 0.03, 0.02);
    for (const o of [this.comPath, this.cpPath, this.comDot, this.zmpDot, this.cpDot, this.plan, this.support,
      this.region, this.arrow]) d.add(o);
    this.reached = (this.run.footholds || []).map((f) => {
      const line = loopLine(COLORS.plan, 4);
      setLoop(line, soleCorners(this.foot, f.x, f.y, f.yaw), 0.003);
      d.add(line);
      return line;
    });
  }

  buildUrdf(run) {
    const loader = new URDFLoader();
    loader.parseVisual = true;
    this.robot = loader.parse(run.urdf);
    this.robot.traverse((o) => {
      if (o.isMesh) o.material = new THREE.MeshStandardMaterial({ color: 0x90a4ae, roughness: 0.7 });
    });
    this.dynamic.add(this.robot);
  }

  buildPendulum() {
    const z0 = this.run.z0;
    this.com = new THREE.Mesh(new THREE.SphereGeometry(0.03, 24, 16), new THREE.MeshStandardMaterial({ color: 0x455a64 }));
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array([0, 0, z0, 0, 0, 0]), 3));
    this.leg = new THREE.Line(g, new THREE.LineBasicMaterial({ color: 0x263238 }));
    const footBox = () => new THREE.Mesh(new THREE.BoxGeometry(this.foot.xf - this.foot.xb, this.foot.yl - this.foot.yr, 0.01),
      new THREE.MeshStandardMaterial({ color: 0x78909c }));
    this.feet = [footBox(), footBox()];
    for (const o of [this.com, this.leg, ...this.feet]) this.dynamic.add(o);
  }

  /// Sets the scene to tick k.
  show(k, follow) {
    const s = this.s, n = s.t.length;
    k = Math.min(Math.max(k, 0), n - 1);
    this.k = k;
    const at = (name) => s[name][k];
    this.comDot.position.set(at('com_x'), at('com_y'), 0.004);
    this.zmpDot.position.set(at('zmp_x'), at('zmp_y'), 0.005);
    this.zmpDot.visible = Number.isFinite(at('zmp_x'));
    this.cpDot.position.set(at('cp_x'), at('cp_y'), 0.006);
    this.plan.position.set(at('plan_x'), at('plan_y'), 0.004);
    this.comPath.geometry.setDrawRange(0, k + 1);
    this.cpPath.geometry.setDrawRange(0, k + 1);
    (this.run.footholds || []).forEach((f, i) => { this.reached[i].visible = f.t <= s.t[k] + 1e-9; });
    const soles = [];
    if (at('fr_c') > 0.5) soles.push(...soleCorners(this.foot, at('fr_x'), at('fr_y'), at('fr_yaw')));
    if (at('fl_c') > 0.5) soles.push(...soleCorners(this.foot, at('fl_x'), at('fl_y'), at('fl_yaw')));
    setLoop(this.support, convexHull(soles), 0.002);
    if (s.reg_x0 && Number.isFinite(at('reg_x0'))) {
      setLoop(this.region, [[at('reg_x0'), at('reg_y0')], [at('reg_x1'), at('reg_y0')], [at('reg_x1'), at('reg_y1')],
        [at('reg_x0'), at('reg_y1')]], 0.003);
    } else this.region.visible = false;
    let body;
    if (this.robot) {
      this.robot.position.set(at('base_x'), at('base_y'), at('base_z'));
      this.robot.quaternion.set(at('base_qx'), at('base_qy'), at('base_qz'), at('base_qw'));
      for (const j of this.run.joints) this.robot.setJointValue(j, at('q_' + j));
      body = this.robot.position.clone();
    } else {
      body = new THREE.Vector3(at('com_x'), at('com_y'), at('com_z'));
      this.com.position.copy(body);
      const a = this.leg.geometry.attributes.position;
      a.setXYZ(0, body.x, body.y, body.z);
      a.setXYZ(1, at('zmp_x'), at('zmp_y'), 0);
      a.needsUpdate = true;
      this.leg.geometry.computeBoundingSphere();
      const pose = [[at('fr_x'), at('fr_y'), at('fr_yaw')], [at('fl_x'), at('fl_y'), at('fl_yaw')]];
      pose.forEach(([x, y, yaw], i) => {
        this.feet[i].position.set(x + Math.cos(yaw) * 0.5 * (this.foot.xf + this.foot.xb),
          y + Math.sin(yaw) * 0.5 * (this.foot.xf + this.foot.xb), 0.005);
        this.feet[i].rotation.set(0, 0, yaw);
      });
    }
    const f = new THREE.Vector3(at('push_x'), at('push_y'), at('push_z'));
    const mag = f.length();
    this.arrow.visible = mag > 1e-6;
    if (this.arrow.visible) {
      const len = mag * this.pushScale, dir = f.clone().normalize();
      this.arrow.position.copy(body.clone().addScaledVector(dir, -len));
      this.arrow.setDirection(dir);
      this.arrow.setLength(len, Math.min(0.04, 0.4 * len), Math.min(0.025, 0.25 * len));
    }
    this.body = body;
    if (follow) {
      const shift = new THREE.Vector3(at('com_x'), at('com_y'), 0.12).sub(this.controls.target);
      this.controls.target.add(shift);
      this.camera.position.add(shift);
      this.controls.update();
    }
    const t = s.t[k];
    // The fall is detected at the end of the last tick the trace has a row for.
    const fallen = this.run.t_fall !== null && (t >= this.run.t_fall - 1e-9 || k === n - 1);
    const violated = (this.run.events || []).filter((e) => e.kind === 'violation' && e.t <= t + 1e-9).map((e) => e.label);
    this.status.textContent = (fallen ? 'FALL (' + this.run.fall_reason.split(' t_fall_s=')[0] + ')  ' : '') +
      (violated.length ? 'violated: ' + violated.join(', ') : '');
    this.render();
  }

  resize(w, h) {
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  render() { this.renderer.render(this.scene, this.camera); }

  /// The screen rectangle (canvas pixels) of everything that moves, for the page's tests.
  dynamicRect() {
    const box = new THREE.Box3().setFromObject(this.dynamic, true);
    const c = this.renderer.domElement;
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (const x of [box.min.x, box.max.x]) for (const y of [box.min.y, box.max.y]) for (const z of [box.min.z, box.max.z]) {
      const p = new THREE.Vector3(x, y, z).project(this.camera);
      const px = (p.x + 1) / 2 * c.width, py = (1 - p.y) / 2 * c.height;
      x0 = Math.min(x0, px); x1 = Math.max(x1, px); y0 = Math.min(y0, py); y1 = Math.max(y1, py);
    }
    return { x0, y0, x1, y1 };
  }
}

/// A time-series panel: one uPlot chart whose cursor line is the slider's time.
function panel(parent, title, t, series, eventsT, onPick) {
  const box = el('div', { class: 'panel' }, parent);
  const data = [t, ...series.map((x) => x.values)];
  const opts = {
    title, width: 600, height: 170,
    cursor: { drag: { x: false, y: false } },
    legend: { live: false },
    scales: { x: { time: false } },
    series: [{ label: 't [s]' }, ...series.map((x, i) => ({
      label: x.label, stroke: CSS_COLORS[x.color ?? i % CSS_COLORS.length], width: 1.5, dash: x.dash, spanGaps: false }))],
    hooks: {
      draw: [(u) => {
        const ctx = u.ctx, top = u.bbox.top, h = u.bbox.height;
        ctx.save();
        for (const e of eventsT) {
          const x = u.valToPos(e.t, 'x', true);
          ctx.strokeStyle = e.kind === 'fall' ? '#b71c1c' : e.kind === 'push' ? '#d81b60' : '#ef6c00';
          ctx.setLineDash([4, 3]);
          ctx.beginPath(); ctx.moveTo(x, top); ctx.lineTo(x, top + h); ctx.stroke();
        }
        ctx.setLineDash([]);
        ctx.strokeStyle = '#000';
        const x = u.valToPos(box.now || 0, 'x', true);
        ctx.beginPath(); ctx.moveTo(x, top); ctx.lineTo(x, top + h); ctx.stroke();
        ctx.restore();
      }],
    },
  };
  const u = new uPlot(opts, data, box);
  u.over.addEventListener('click', (e) => onPick(u.posToVal(e.offsetX, 'x')));
  box.chart = u;
  return box;
}

export function start(data) {
  const style = document.createElement('style');
  style.textContent = uplotCss;
  document.head.appendChild(style);
  const root = document.getElementById('gp-replay');
  const views = el('div', { class: 'views' }, root);
  let fmax = 0;
  for (const r of data.runs) {
    const [x, y, z] = ['push_x', 'push_y', 'push_z'].map((c) => r.series[c]);
    for (let i = 0; i < x.v.length; ++i) fmax = Math.max(fmax, Math.hypot(x.v[i] / x.k, y.v[i] / y.k, z.v[i] / z.k));
  }
  const pushScale = fmax > 0 ? PUSH_ARROW_M / fmax : 0;
  const runs = data.runs.map((r) => new View(r, data.foot, views, pushScale));
  const a = runs[0].s;
  const n = Math.max(...runs.map((r) => r.s.t.length));
  const dt = data.dt;

  const bar = el('div', { class: 'bar' }, root);
  const play = el('button', { id: 'gp-play', text: 'play' }, bar);
  const speed = el('select', { id: 'gp-speed' }, bar);
  for (const v of ['1', '0.25']) el('option', { value: v, text: v + 'x' }, speed);
  const followBox = el('label', {}, bar);
  const follow = el('input', { type: 'checkbox', id: 'gp-follow' }, followBox);
  follow.checked = data.follow !== false;
  followBox.appendChild(document.createTextNode(' camera follows'));
  const readout = el('span', { id: 'gp-time', class: 'time' }, bar);
  const track = el('div', { class: 'track' }, root);
  const slider = el('input', { type: 'range', id: 'gp-slider', min: '0', max: String(n - 1), value: '0', step: '1' }, track);
  const marks = el('div', { class: 'marks' }, track);
  const tEnd = dt * (n - 1);
  const allEvents = [];
  runs.forEach((r, i) => (r.run.events || []).forEach((e) => allEvents.push({ ...e, run: i })));
  if (data.first_difference) allEvents.push({ ...data.first_difference, kind: 'difference', run: -1 });
  for (const e of allEvents) {
    const m = el('div', { class: 'mark ' + e.kind, title: (runs.length > 1 && e.run >= 0 ? runs[e.run].run.label + ': ' : '') +
      e.label + ' at ' + e.t.toFixed(3) + ' s' }, marks);
    m.style.left = (100 * e.t / tEnd) + '%';
    m.addEventListener('click', () => setTick(Math.round(e.t / dt)));
  }
  const legend = el('div', { class: 'legend' }, root);
  legend.innerHTML = '<span style="color:#2e7d32">&#9679; COM ground projection and path</span> ' +
    '<span style="color:#c62828">&#9679; ZMP/COP</span> <span style="color:#1565c0">&#9679; capture point and path' +
    (a.reg_x0 ? ', capture region' : '') + '</span> <span style="color:#000">&#9633; support polygon</span> ' +
    '<span style="color:#ef6c00">&#9675; planned foothold, &#9633; reached footholds</span> ' +
    '<span style="color:#d81b60">&#8594; push while it acts, length in proportion to its force (' + PUSH_ARROW_M +
    ' m for the strongest, ' + fmax.toFixed(1) + ' N)</span>';
  const panels = el('div', { class: 'panels' }, root);
  const evT = allEvents.filter((e) => e.run <= 0);
  const pick = (t) => setTick(Math.round(t / dt));
  const charts = [];
  const marginSeries = [], lateral = [], sagittal = [];
  runs.forEach((r, i) => {
    const dash = i ? [6, 4] : undefined, tag = runs.length > 1 ? ' ' + r.run.label : '';
    (r.run.margins || []).forEach((m, j) => marginSeries.push({ label: m + tag, values: pad(r.s['m_' + m], n), color: j, dash }));
    lateral.push({ label: 'COM' + tag, values: pad(r.s.com_ay, n), color: 0, dash },
      { label: 'ZMP' + tag, values: pad(r.s.zmp_ay, n), color: 1, dash }, { label: 'CP' + tag, values: pad(r.s.cp_ay, n), color: 2, dash });
    sagittal.push({ label: 'COM' + tag, values: pad(r.s.com_ax, n), color: 0, dash },
      { label: 'ZMP' + tag, values: pad(r.s.zmp_ax, n), color: 1, dash }, { label: 'CP' + tag, values: pad(r.s.cp_ax, n), color: 2, dash });
  });
  const tAxis = Float64Array.from({ length: n }, (_, i) => i * dt);
  charts.push(panel(panels, 'margins per requirement (unit of each requirement)', tAxis, marginSeries, evT, pick));
  charts.push(panel(panels, 'lateral, support frame y [m]', tAxis, lateral, evT, pick));
  charts.push(panel(panels, 'sagittal, support frame x [m]', tAxis, sagittal, evT, pick));

  let k = 0, playing = false, last = null, clock = 0;
  function setTick(kk) {
    k = Math.min(Math.max(Math.round(kk), 0), n - 1);
    slider.value = String(k);
    clock = k * dt;
    for (const v of runs) v.show(k, follow.checked);
    readout.textContent = 't = ' + (k * dt).toFixed(3) + ' s / ' + tEnd.toFixed(3) + ' s';
    for (const c of charts) { c.now = k * dt; c.chart.redraw(false, false); }
  }
  slider.addEventListener('input', () => setTick(Number(slider.value)));
  play.addEventListener('click', () => {
    playing = !playing;
    play.textContent = playing ? 'pause' : 'play';
    if (playing && k >= n - 1) setTick(0);
    last = null;
    if (playing) requestAnimationFrame(frame);
  });
  function frame(now) {
    if (!playing) return;
    if (last !== null) clock += (now - last) / 1000 * Number(speed.value);
    last = now;
    const kk = Math.floor(clock / dt + 1e-9);
    if (kk >= n - 1) { setTick(n - 1); playing = false; play.textContent = 'play'; return; }
    if (kk !== k) { const c = clock; setTick(kk); clock = c; }
    requestAnimationFrame(frame);
  }
  function layout() {
    const w = Math.max(320, Math.floor((views.clientWidth - 8 * (runs.length - 1)) / runs.length));
    const h = Math.max(260, Math.min(520, Math.floor(window.innerHeight * 0.5)));
    for (const v of runs) v.resize(w, h);
    const pw = Math.max(300, Math.floor(panels.clientWidth / Math.min(3, charts.length)) - 12);
    for (const c of charts) c.chart.setSize({ width: pw, height: 170 });
  }
  window.addEventListener('resize', layout);
  layout();
  setTick(0);
  // What the page's tests read (tests/browser/replay_page_test.mjs).
  window.gpReplay = {
    n, dt, setTick, tick: () => k,
    bodies: () => runs.map((v) => [v.body.x, v.body.y, v.body.z]),
    rects: () => runs.map((v) => v.dynamicRect()),
    ready: true,
    readyMs: performance.now(),  // from the navigation's start to the first frame drawn
  };
}

function pad(x, n) {
  if (!x) return new Float64Array(n).fill(NaN);
  if (x.length >= n) return x;
  const out = new Float64Array(n).fill(NaN);
  out.set(x);
  return out;
}
