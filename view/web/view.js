// hybridnav view: the page of `hybridnav view` and `hybridnav run --live` (docs/view.md). It draws
// the arena on a canvas of its own (the scene the snapshots draw, sent by the program: zero-set
// polylines, bodies, goals, robots) and the run plots with uPlot. No network beyond its own server;
// an exported file (--html) carries its data inside.
'use strict';
(function () {
  const CONFIG = window.HYBRIDNAV_CONFIG || {};
  const app = document.getElementById('app');
  const api = (window.hybridnav = { ready: false, frameTimes: [], drawTimes: [], firstFrameMs: null, errors: [] });
  const state = { t: 0, t0: 0, t1: 0, step: 0.1, playing: false, speed: 1, follow: true, layout: 'overlay',
                  runs: [], overlay: null, views: [], charts: [], selected: null, live: false, liveEnded: false };

  // ---------------------------------------------------------------------------------------------
  // Data
  function embeddedData() {
    const el = document.getElementById('hybridnav-data');
    if (!el || !el.textContent.trim()) return null;
    return decodeArrays(JSON.parse(el.textContent));
  }
  async function fetchJson(url) {
    const r = await fetch(url);
    if (!r.ok) throw new Error(url + ': ' + r.status + ' ' + (await r.text()));
    return decodeArrays(await r.json());
  }
  // {"f32": base64} and {"f64": base64} (little-endian floats, view_data.hpp) into typed arrays.
  function b64buffer(s) {
    if (Uint8Array.fromBase64) return Uint8Array.fromBase64(s).buffer;
    const bin = atob(s), u = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) u[i] = bin.charCodeAt(i);
    return u.buffer;
  }
  function decodeArrays(v) {
    if (Array.isArray(v)) { for (let i = 0; i < v.length; i++) v[i] = decodeArrays(v[i]); return v; }
    if (v && typeof v === 'object') {
      if (typeof v.f32 === 'string') return new Float32Array(b64buffer(v.f32));
      if (typeof v.f64 === 'string') return new Float64Array(b64buffer(v.f64));
      for (const k of Object.keys(v)) v[k] = decodeArrays(v[k]);
    }
    return v;
  }

  // Index of the last element of sorted a that is <= v (0 when v is before the first).
  function lastAtOrBefore(a, v) {
    let lo = 0, hi = a.length - 1;
    if (hi < 0 || v <= a[0]) return 0;
    if (v >= a[hi]) return hi;
    while (hi - lo > 1) { const m = (lo + hi) >> 1; if (a[m] <= v) lo = m; else hi = m; }
    return lo;
  }
  function angleLerp(a, b, f) {
    let d = b - a;
    while (d > Math.PI) d -= 2 * Math.PI;
    while (d < -Math.PI) d += 2 * Math.PI;
    return a + f * d;
  }
  // Robot i of a run at time t: P, heading, axle centre (as engine::RunFolderContents::pose_at), speeds.
  function poseAt(run, i, t) {
    const tr = run.traj, n = tr.n, T = tr.t;
    if (!T.length) return null;
    const k = lastAtOrBefore(T, t);
    const k2 = Math.min(k + 1, T.length - 1);
    const f = k2 > k && t > T[k] ? Math.min(1, (t - T[k]) / (T[k2] - T[k])) : 0;
    const a = k * n + i, b = k2 * n + i;
    const lerp = (arr) => arr ? arr[a] + f * (arr[b] - arr[a]) : null;
    const x = lerp(tr.x), y = lerp(tr.y), th = angleLerp(tr.th[a], tr.th[b], f);
    const L = run.scene.robots[i].lookahead;
    let ax, ay;
    if (tr.ax) {
      const ox = (tr.x[a] - tr.ax[a]) + f * ((tr.x[b] - tr.ax[b]) - (tr.x[a] - tr.ax[a]));
      const oy = (tr.y[a] - tr.ay[a]) + f * ((tr.y[b] - tr.ay[b]) - (tr.y[a] - tr.ay[a]));
      ax = x - ox; ay = y - oy;
    } else { ax = x - L * Math.cos(th); ay = y - L * Math.sin(th); }
    const pick = (arr) => arr ? arr[f < 0.5 ? a : b] : null;
    return { x, y, theta: th, ax, ay, v: pick(tr.v), w: pick(tr.w), wl: pick(tr.wl), wr: pick(tr.wr) };
  }
  function seriesAt(run, name, t) {
    const s = run.series;
    if (!s || !s[name] || !s.t_s || !s.t_s.length) return null;
    return s[name][lastAtOrBefore(s.t_s, t)];
  }
  function fmt(v, d) {
    if (v === null || v === undefined || !isFinite(v)) return '–';
    const a = Math.abs(v);
    if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(d === undefined ? 2 : d);
    return v.toFixed(d === undefined ? 3 : d);
  }
  function runTimes(run) { const T = run.traj.t; return T.length ? [T[0], T[T.length - 1]] : [0, 0]; }

  // ---------------------------------------------------------------------------------------------
  // Arena canvas: one per shown run (side by side) or one for all (overlay).
  // Overlaid runs: robot bodies in the run's colour (its series colour in the plots).
  const runColor = (run, ri) => run.color || ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#8c564b'][ri % 5];
  class ArenaView {
    constructor(container, runs, title) {
      this.runs = runs;
      this.box = document.createElement('div');
      this.box.className = 'arena';
      const h = document.createElement('h3');
      h.textContent = title;
      this.box.appendChild(h);
      // Three stacked canvases: the arena (redrawn on pan/zoom only), the trails (extended as time
      // moves on) and the robots (redrawn every frame), so that a frame repaints little.
      this.stack = document.createElement('div');
      this.stack.style.position = 'relative';
      this.box.appendChild(this.stack);
      const layer = () => { const c = document.createElement('canvas'); c.style.position = 'absolute'; c.style.left = '0'; c.style.top = '0'; this.stack.appendChild(c); return c; };
      this.baseCanvas = layer();
      this.trailCanvas = layer();
      this.canvas = layer();
      const hint = document.createElement('div');
      hint.className = 'hint';
      hint.textContent = 'drag: pan · wheel: zoom · double-click: fit · hover/click a robot';
      this.box.appendChild(hint);
      this.tip = document.createElement('div');
      this.tip.className = 'tooltip';
      this.tip.style.display = 'none';
      this.box.appendChild(this.tip);
      container.appendChild(this.box);
      this.ctx = this.canvas.getContext('2d');
      this.baseCtx = this.baseCanvas.getContext('2d');
      this.trailCtx = this.trailCanvas.getContext('2d');
      this.zoom = 1; this.panX = 0; this.panY = 0;
      this.hover = null; this.pinned = null;
      this.staticLayer = null; this.trailLayer = null; this.trailUpTo = null;
      this.resize();
      this.bindEvents();
    }
    get view() { return this.runs[0].scene.view; }
    resize() {
      const w = Math.max(300, this.box.clientWidth - 2);
      const v = this.view;
      const aspect = (v[3] - v[2]) / (v[1] - v[0]);
      const h = Math.round(Math.max(220, Math.min(w * aspect, (window.innerHeight || 800) * 0.62)));
      const dpr = window.devicePixelRatio || 1;
      this.cssW = w; this.cssH = h; this.dpr = dpr;
      this.stack.style.height = h + 'px';
      for (const c of [this.baseCanvas, this.trailCanvas, this.canvas]) {
        c.style.width = w + 'px'; c.style.height = h + 'px';
        c.width = Math.round(w * dpr); c.height = Math.round(h * dpr);
      }
      this.invalidate();
    }
    invalidate() { this.staticDrawn = false; this.trailUpTo = null; }
    // World (m) to CSS pixels.
    transform() {
      const v = this.view, m = 14;
      const s0 = Math.min((this.cssW - 2 * m) / (v[1] - v[0]), (this.cssH - 2 * m) / (v[3] - v[2]));
      const s = s0 * this.zoom;
      const cx = (v[0] + v[1]) / 2, cy = (v[2] + v[3]) / 2;
      const ox = this.cssW / 2 + this.panX - s * cx, oy = this.cssH / 2 + this.panY + s * cy;
      return { s, ox, oy, X: (x) => ox + s * x, Y: (y) => oy - s * y, wx: (px) => (px - ox) / s, wy: (py) => (oy - py) / s };
    }
    bindEvents() {
      let drag = null;
      const c = this.canvas;
      c.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY, px: this.panX, py: this.panY, moved: false }; c.setPointerCapture(e.pointerId); });
      c.addEventListener('pointermove', (e) => {
        if (drag) {
          const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
          if (Math.abs(dx) + Math.abs(dy) > 3) drag.moved = true;
          if (drag.moved) { this.panX = drag.px + dx; this.panY = drag.py + dy; this.invalidate(); requestDraw(); }
          return;
        }
        this.hover = this.pick(e.offsetX, e.offsetY);
        this.showTip(e.offsetX, e.offsetY);
      });
      c.addEventListener('pointerup', (e) => {
        if (drag && !drag.moved) { this.pinned = this.pick(e.offsetX, e.offsetY); this.showTip(e.offsetX, e.offsetY); requestDraw(); }
        drag = null;
      });
      c.addEventListener('pointerleave', () => { this.hover = null; this.showTip(); });
      c.addEventListener('wheel', (e) => {
        e.preventDefault();
        const k = Math.exp(-e.deltaY * 0.0015);
        const tf = this.transform();
        const wx = tf.wx(e.offsetX), wy = tf.wy(e.offsetY);
        this.zoom = Math.min(200, Math.max(0.2, this.zoom * k));
        const t2 = this.transform();
        this.panX += e.offsetX - t2.X(wx); this.panY += e.offsetY - t2.Y(wy);
        this.invalidate(); requestDraw();
      }, { passive: false });
      c.addEventListener('dblclick', () => { this.zoom = 1; this.panX = 0; this.panY = 0; this.invalidate(); requestDraw(); });
    }
    // The robot under a CSS pixel: [run index, robot index] or null.
    pick(px, py) {
      const tf = this.transform();
      let best = null, bestD = Infinity;
      this.runs.forEach((run, ri) => {
        for (let i = 0; i < run.traj.n; i++) {
          const p = poseAt(run, i, clampT(run, state.t));
          if (!p) continue;
          const rad = Math.max(run.scene.robots[i].body_r * tf.s, 6);
          const d = Math.hypot(tf.X(p.ax) - px, tf.Y(p.ay) - py);
          if (d < rad * 1.4 && d < bestD) { best = [ri, i]; bestD = d; }
        }
      });
      return best;
    }
    showTip(px, py) {
      const sel = this.hover || this.pinned;
      if (!sel) { this.tip.style.display = 'none'; return; }
      const [ri, i] = sel, run = this.runs[ri], t = clampT(run, state.t);
      const p = poseAt(run, i, t);
      let near = null, nd = Infinity;
      for (let j = 0; j < run.traj.n; j++) {
        if (j === i) continue;
        const q = poseAt(run, j, t);
        const d = Math.hypot(q.x - p.x, q.y - p.y);
        if (d < nd) { nd = d; near = j; }
      }
      const r = run.scene.robots[i];
      const lines = [(this.runs.length > 1 ? run.label + ' · ' : '') + 'robot ' + r.name + (this.pinned ? '' : ''),
        'P = (' + fmt(p.x, 4) + ', ' + fmt(p.y, 4) + ') m   θ = ' + fmt(p.theta, 3) + ' rad',
        'v = ' + fmt(p.v, 3) + ' m/s   ω = ' + fmt(p.w, 3) + ' rad/s',
        'wheels L ' + fmt(p.wl, 2) + ', R ' + fmt(p.wr, 2) + ' rad/s' + (r.wheel_max ? ' (limit ' + fmt(r.wheel_max, 2) + ')' : ''),
        near === null ? 'no neighbour' : 'nearest: robot ' + run.scene.robots[near].name + ' at ' + fmt(nd, 3) + ' m'];
      this.tip.textContent = lines.join('\n');
      this.tip.style.display = 'block';
      const tf = this.transform();
      const x = px === undefined ? tf.X(p.ax) : px, y = py === undefined ? tf.Y(p.ay) : py;
      const left = x + 24 + 250 < this.cssW ? x + 24 : x - 24 - 250;
      this.tip.style.left = Math.max(0, left) + 'px';
      this.tip.style.top = Math.max(24, y - 30) + 'px';
      api.tooltip = lines;
    }
    drawStatic(tf) {
      const g = this.baseCtx;
      g.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
      g.fillStyle = '#ffffff'; g.fillRect(0, 0, this.cssW, this.cssH);
      const sc = this.runs[0].scene;
      for (const b of sc.bodies) {
        g.save();
        g.translate(tf.X(b.cx), tf.Y(b.cy)); g.rotate(-b.yaw);
        g.beginPath();
        if (b.shape === 'box') g.rect(-b.sx / 2 * tf.s, -b.sy / 2 * tf.s, b.sx * tf.s, b.sy * tf.s);
        else if (b.shape === 'disc') g.arc(0, 0, b.r * tf.s, 0, 2 * Math.PI);
        else if (b.shape === 'ellipse') g.ellipse(0, 0, b.rx * tf.s, b.ry * tf.s, 0, 0, 2 * Math.PI);
        g.restore();
        if (b.shape === 'polygon' && b.polygon) {
          g.beginPath();
          for (let k = 0; k < b.polygon.length; k += 2) g[k ? 'lineTo' : 'moveTo'](tf.X(b.polygon[k]), tf.Y(b.polygon[k + 1]));
          g.closePath();
        }
        g.fillStyle = b.fill; g.fill();
        if (b.outline_px > 0) { g.strokeStyle = b.outline; g.lineWidth = b.outline_px; g.stroke(); }
      }
      for (const c of sc.curves) {
        const p = c.points;
        g.beginPath();
        for (let k = 0; k < p.length; k += 2) g[k ? 'lineTo' : 'moveTo'](tf.X(p[k]), tf.Y(p[k + 1]));
        if (c.closed) g.closePath();
        g.strokeStyle = c.color; g.lineWidth = c.width_px;
        g.setLineDash(c.dash_px > 0 ? [c.dash_px, c.gap_px] : []);
        g.stroke();
      }
      g.setLineDash([]);
      for (const goal of sc.goals) {
        const x = tf.X(goal.x), y = tf.Y(goal.y), h = goal.size_px / 2;
        g.strokeStyle = goal.color; g.lineWidth = 2.5;
        g.beginPath(); g.moveTo(x - h, y - h); g.lineTo(x + h, y + h); g.moveTo(x - h, y + h); g.lineTo(x + h, y - h); g.stroke();
      }
      const v = sc.view;
      g.strokeStyle = '#333'; g.lineWidth = 1.5;
      g.strokeRect(tf.X(v[0]), tf.Y(v[3]), (v[1] - v[0]) * tf.s, (v[3] - v[2]) * tf.s);
      // 0.5 m scale bar
      const bar = Math.min(v[1] - v[0], v[3] - v[2]) >= 1 ? 0.5 : 0.1;
      g.fillStyle = '#333'; g.fillRect(10, this.cssH - 12, bar * tf.s, 3);
      g.font = '11px sans-serif'; g.fillText(bar + ' m', 14 + bar * tf.s, this.cssH - 8);
    }
    trailStart(run, t) { const ts = run.scene.trail_s; return ts > 0 ? Math.max(runTimes(run)[0], t - ts) : runTimes(run)[0]; }
    // Trails are kept on a layer of their own and extended while time moves forward (whole-path trails).
    drawTrails(tf) {
      const fixedStart = this.runs.every((r) => !(r.scene.trail_s > 0));
      const t = state.t;
      const lg = this.trailCtx;
      lg.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
      lg.lineCap = 'round'; lg.lineJoin = 'round';
      const fresh = !fixedStart || this.trailUpTo === null || t < this.trailUpTo;
      if (fresh) lg.clearRect(0, 0, this.cssW, this.cssH);
      const draw = (ctx, from, to) => {
        this.runs.forEach((run, ri) => {
          const T = run.traj.t, n = run.traj.n, tr = run.traj;
          if (!T.length) return;  // a live run before its first sample
          const tt = clampT(run, to), tf0 = from === null ? this.trailStart(run, to) : clampT(run, from);
          const k0 = lastAtOrBefore(T, tf0), k1 = lastAtOrBefore(T, tt);
          for (let i = 0; i < n; i++) {
            ctx.beginPath();
            const p0 = poseAt(run, i, tf0);
            ctx.moveTo(tf.X(p0.x), tf.Y(p0.y));
            for (let k = k0 + 1; k <= k1; k++) ctx.lineTo(tf.X(tr.x[k * n + i]), tf.Y(tr.y[k * n + i]));
            const p1 = poseAt(run, i, tt);
            ctx.lineTo(tf.X(p1.x), tf.Y(p1.y));
            ctx.strokeStyle = run.scene.robots[i].color;
            ctx.globalAlpha = this.runs.length > 1 ? 0.75 : 1;
            ctx.lineWidth = 2;
            ctx.setLineDash(this.runs.length > 1 && ri > 0 ? [6 + 2 * ri, 3] : []);
            ctx.stroke();
          }
        });
        ctx.globalAlpha = 1; ctx.setLineDash([]);
      };
      if (!fixedStart) { draw(lg, null, t); this.trailUpTo = null; return; }
      if (fresh) draw(lg, -Infinity, t);
      else if (t > this.trailUpTo) draw(lg, this.trailUpTo, t);
      this.trailUpTo = t;
    }
    drawRobot(g, tf, run, ri, i, p) {
      const r = run.scene.robots[i], s = tf.s;
      const X = tf.X(p.ax), Y = tf.Y(p.ay);
      const sel = (this.pinned && this.pinned[0] === ri && this.pinned[1] === i) || (this.hover && this.hover[0] === ri && this.hover[1] === i);
      if (r.collision_r > 0) {
        g.beginPath(); g.arc(tf.X(p.x), tf.Y(p.y), r.collision_r * s, 0, 2 * Math.PI);
        g.strokeStyle = r.color; g.globalAlpha = 0.35; g.lineWidth = 1; g.stroke(); g.globalAlpha = 1;
      }
      g.save();
      g.translate(X, Y); g.rotate(-p.theta);
      // body
      g.beginPath(); g.arc(0, 0, r.body_r * s, 0, 2 * Math.PI);
      g.fillStyle = this.runs.length > 1 ? runColor(run, ri) : r.body;
      g.fill();
      g.lineWidth = sel ? 2.5 : 1; g.strokeStyle = sel ? '#000' : '#5a3a10'; g.stroke();
      // wheels (on the body's rim, as the snapshots draw them)
      g.fillStyle = '#2b2b2b';
      for (const side of [-1, 1]) g.fillRect(-r.wheel_r * s, side * r.axle / 2 * s - r.wheel_w / 2 * s, 2 * r.wheel_r * s, r.wheel_w * s);
      // heading and LED (number colour)
      const b = r.body_r * s;
      g.beginPath(); g.moveTo(b * 0.62, 0); g.lineTo(b * 0.12, b * 0.3); g.lineTo(b * 0.12, -b * 0.3); g.closePath(); g.fillStyle = '#2b2b2b'; g.fill();
      g.beginPath(); g.arc(-b * 0.35, b * 0.12, Math.max(1.5, b * 0.2), 0, 2 * Math.PI); g.fillStyle = r.color; g.fill();
      g.lineWidth = 0.8; g.strokeStyle = '#fff'; g.stroke();
      g.restore();
      // controlled point P
      g.beginPath(); g.arc(tf.X(p.x), tf.Y(p.y), 2, 0, 2 * Math.PI); g.fillStyle = '#000'; g.fill();
      if (s * r.body_r > 5) {
        g.font = '600 ' + Math.round(Math.min(16, Math.max(10, s * r.body_r * 0.7))) + 'px sans-serif';
        g.fillStyle = r.color; g.lineWidth = 3; g.strokeStyle = '#fff';
        const tx = X + r.body_r * s * 0.85, ty = Y - r.body_r * s * 0.85;
        g.strokeText(r.name, tx, ty); g.fillText(r.name, tx, ty);
      }
    }
    draw() {
      // A frame whose time, data, view and selection are those of the last draw repaints nothing
      // (the read-out's own frames while following a live run).
      const key = state.t + '|' + this.runs.map((r) => r.traj.t.length).join(',') + '|' + this.hover + '|' + this.pinned;
      if (this.staticDrawn && key === this.drawnKey) return 0;
      this.drawnKey = key;
      const t0 = performance.now();
      const tf = this.transform();
      const g = this.ctx;
      if (!this.staticDrawn) { this.drawStatic(tf); this.staticDrawn = true; }
      if (state.t !== this.trailUpTo) this.drawTrails(tf);
      g.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
      g.clearRect(0, 0, this.cssW, this.cssH);
      this.runs.forEach((run, ri) => {
        const t = clampT(run, state.t);
        const poses = [];
        for (let i = 0; i < run.traj.n; i++) poses.push(poseAt(run, i, t));
        if (!poses.length || !poses[0]) return;
        g.setLineDash([6, 4]); g.strokeStyle = '#6e6e6e'; g.lineWidth = 1.5;
        for (const [a, b] of run.scene.links) {
          g.beginPath(); g.moveTo(tf.X(poses[a].x), tf.Y(poses[a].y)); g.lineTo(tf.X(poses[b].x), tf.Y(poses[b].y)); g.stroke();
        }
        g.setLineDash([]);
        poses.forEach((p, i) => this.drawRobot(g, tf, run, ri, i, p));
      });
      if (this.hover || this.pinned) this.showTip();
      return performance.now() - t0;
    }
  }
  function clampT(run, t) { const [a, b] = runTimes(run); return Math.min(b, Math.max(a, t)); }

  // ---------------------------------------------------------------------------------------------
  // Plots (uPlot): the run plots the program sends (or the live plots), a cursor line at the
  // slider's time on every plot; a click on a plot moves the time there.
  function plotData(model, plot, logY) {
    const groups = new Map();
    plot.series.forEach((s, i) => { if (!groups.has(s.x)) groups.set(s.x, []); groups.get(s.x).push(i); });
    // uPlot wants null for gaps (NaN in the data; values <= 0 on a log axis).
    const clean = (y) => Array.from(y, (v) => (v === null || Number.isNaN(v) || (logY && v <= 0) ? null : v));
    if (groups.size === 1) {
      const [xi] = groups.keys();
      return { data: [model.xs[xi], ...plot.series.map((s) => clean(s.y))], order: plot.series.map((_, i) => i) };
    }
    const tables = [], order = [];
    for (const [xi, idx] of groups) { tables.push([model.xs[xi], ...idx.map((i) => clean(plot.series[i].y))]); order.push(...idx); }
    return { data: uPlot.join(tables), order };
  }
  function makeChart(container, model, plot, width) {
    const box = document.createElement('div');
    box.className = 'plot';
    box.dataset.plot = plot.id;
    container.appendChild(box);
    const { data, order } = plotData(model, plot, plot.y_log);
    const refs = plot.refs || [];
    const series = [{ label: 't (s)', value: (u, v) => v === null ? '–' : v.toFixed(2) }];
    for (const i of order) {
      const s = plot.series[i];
      series.push({ label: s.name, stroke: s.color, width: 1.5, dash: s.dash ? [8, 4] : undefined, spanGaps: false, points: { show: false },
                    value: (u, v) => fmt(v) });
    }
    const yScale = plot.y_log ? { distr: 3, log: 10 } : {};
    if (plot.y_range) yScale.range = () => plot.y_range;
    const opts = {
      title: plot.title, width, height: 230,
      scales: { x: { time: false }, y: yScale },
      axes: [{ label: plot.x_label, size: 40 }, { label: plot.y_label, size: 60,
              values: plot.y_log ? (u, vals) => vals.map((v) => v === null ? '' : (v >= 0.01 && v < 1e5 ? String(+v.toPrecision(3)) : v.toExponential(0))) : undefined }],
      series,
      legend: { live: true },
      cursor: { sync: { key: 'hybridnav' }, drag: { x: false, y: false }, points: { show: false } },
      hooks: {
        draw: [(u) => {
          const g = u.ctx;
          g.save();
          for (const r of refs) {
            g.strokeStyle = r.color; g.lineWidth = 1.2 * devicePixelRatio;
            g.setLineDash(r.dash ? [5 * devicePixelRatio, 4 * devicePixelRatio] : []);
            g.beginPath();
            if (r.vertical) {
              const x = u.valToPos(r.value, 'x', true);
              if (x < u.bbox.left || x > u.bbox.left + u.bbox.width) continue;
              g.moveTo(x, u.bbox.top); g.lineTo(x, u.bbox.top + u.bbox.height);
            } else {
              if (plot.y_log && r.value <= 0) continue;
              const y = u.valToPos(r.value, 'y', true);
              if (y < u.bbox.top || y > u.bbox.top + u.bbox.height) continue;
              g.moveTo(u.bbox.left, y); g.lineTo(u.bbox.left + u.bbox.width, y);
            }
            g.stroke();
          }
          g.restore();
        }],
      },
    };
    const u = new uPlot(opts, data, box);
    const line = document.createElement('div');
    line.className = 'cursor-line';
    u.over.appendChild(line);
    u.over.addEventListener('click', (e) => { setTime(u.posToVal(e.offsetX, 'x'), true); });
    const names = refs.filter((r, i) => r.name && refs.findIndex((q) => q.name === r.name) === i).map((r) => r.name);
    if (names.length) {
      const note = document.createElement('div');
      note.style.cssText = 'font-size:11px;color:#666;padding:0 6px';
      note.textContent = 'lines: ' + names.join(' · ');
      box.appendChild(note);
    }
    return { u, line, plot, model, box };
  }
  function moveCursors() {
    for (const c of state.charts) {
      const x = c.u.valToPos(state.t, 'x');
      c.line.dataset.x = x;
      c.line.style.transform = 'translateX(' + x + 'px)';
      // The plot area's width as uPlot laid it out (CSS px): reading clientWidth here would force a
      // layout on every call after the read-out changed.
      c.line.style.display = x >= 0 && x <= c.u.bbox.width / (c.u.pxRatio || devicePixelRatio || 1) ? 'block' : 'none';
    }
  }
  api.plotCursorTimes = () => state.charts.map((c) => c.u.posToVal(parseFloat(c.line.dataset.x), 'x'));
  api.plotIds = () => state.charts.map((c) => c.plot.id);

  // ---------------------------------------------------------------------------------------------
  // Time, play, readout
  let drawPending = false;
  function requestDraw() { if (!drawPending) { drawPending = true; requestAnimationFrame(frame); } }
  let lastFrame = null, lastWall = null, lastUi = -Infinity, uiPending = false, uiStale = false, lastFrameAt = -Infinity;
  // While following a live run the read-out is brought up to date by the batches' own frames; a
  // frame of its own only when none came for a while (the run stalled or ended).
  function scheduleUi() {
    if (uiPending) return;
    uiPending = true;
    setTimeout(function check() {
      if (!uiStale) { uiPending = false; return; }
      if (performance.now() - lastFrameAt < 200) { setTimeout(check, 200); return; }
      uiPending = false;
      requestDraw();
    }, 300);
  }
  function frame(now) {
    drawPending = false;
    lastFrameAt = now;
    if (state.playing && lastWall !== null) {
      const dt = (now - lastWall) / 1000 * state.speed;
      let t = state.t + dt;
      if (t >= state.t1) { t = state.t1; if (!state.live || state.liveEnded) setPlaying(false); }
      state.t = t;
    }
    lastWall = now;
    let drawMs = 0;
    for (const v of state.views) drawMs += v.draw();
    if (api.firstFrameMs === null) api.firstFrameMs = performance.now();
    if (state.playing) {
      if (lastFrame !== null) api.frameTimes.push(now - lastFrame);
      api.drawTimes.push(drawMs);
    }
    lastFrame = state.playing ? now : null;
    // The slider, the read-out and the plot cursors follow at 10 Hz while playing, 4 Hz while
    // following a live run (each update lays out and repaints the page), at once otherwise.
    const following = state.live && !state.liveEnded && state.follow;
    if ((!state.playing && !following) || now - lastUi >= (following ? 250 : 100)) { lastUi = now; uiStale = false; syncControls(); moveCursors(); }
    else if (following) { uiStale = true; scheduleUi(); }
    if (state.plotsPending) { state.plotsPending = false; setTimeout(() => { buildPlots(); api.plotsReadyMs = performance.now(); announceReady(); }, 0); }
    if (state.playing) requestDraw(); else lastWall = null;
  }
  // A live page tells the server once it has drawn the scene with its plots (after their paint):
  // `run --live-wait` starts the run then, seen from t = 0 and not sharing the CPU with our start.
  function announceReady() {
    if (!state.readyPending) return;
    state.readyPending = false;
    requestAnimationFrame(() => setTimeout(() => { fetch('live/ready', { cache: 'no-store' }).then(() => { api.liveReady = true; }).catch(() => {}); }, 0));
  }
  function setPlaying(p) {
    state.playing = p;
    lastWall = null; lastFrame = null;
    const b = document.getElementById('play');
    if (b) b.textContent = p ? '❚❚ pause' : '▶ play';
    if (p) { if (state.t >= state.t1 && !state.live) state.t = state.t0; requestDraw(); }
  }
  function setTime(t, user) {
    state.t = Math.min(state.t1, Math.max(state.t0, t));
    if (user && state.live) state.follow = state.t >= state.t1 - 1e-9;
    requestDraw();
  }
  function syncControls() {
    const s = document.getElementById('slider');
    if (!s) return;
    s.min = state.t0; s.max = state.t1; s.step = 'any';
    if (document.activeElement !== s || state.playing) s.value = state.t;
    document.getElementById('time').textContent = 't = ' + state.t.toFixed(2) + ' s / ' + state.t1.toFixed(2) + ' s';
    const ro = document.getElementById('readout');
    const lines = state.runs.map((run) => {
      const t = clampT(run, state.t);
      const k = [seriesAt(run, 'gamma1', t), seriesAt(run, 'gamma2', t)];
      for (let j = 1; run.series && run.series['chi_' + j]; j++) k.push(seriesAt(run, 'chi_' + j, t));
      const kText = k[0] === null || k[0] === undefined ? '–' : '(' + k.map((v) => fmt(v, 3)).join(', ') + ')';
      return '<div><span class="swatch" style="background:' + (state.runs.length > 1 ? runColor(run, state.runs.indexOf(run)) : run.scene.robots[0].body) +
        '"></span><b>' + escapeHtml(run.label) + '</b> · t = ' + t.toFixed(2) + ' s · V = ' + fmt(seriesAt(run, 'V', t)) +
        ' · least pair distance = ' + fmt(seriesAt(run, 'min_pair_distance_m', t)) + ' m · k = ' + kText + '</div>';
    });
    const html = lines.join('');
    if (ro.dataset.html !== html) { ro.innerHTML = html; ro.dataset.html = html; }
  }
  function escapeHtml(s) { return String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]); }

  // ---------------------------------------------------------------------------------------------
  // Pages
  function header(text, note) {
    app.innerHTML = '';
    const h = document.createElement('header');
    h.innerHTML = '<span class="title">hybridnav view</span><span>' + escapeHtml(text) + '</span>' + (note ? '<span class="note">' + escapeHtml(note) + '</span>' : '');
    app.appendChild(h);
    return h;
  }
  function showRuns(data, back) {
    state.runs = data.runs;
    state.overlay = data.overlay || null;
    const names = new Set(state.runs.map((r) => r.scenario));
    state.layout = state.runs.length > 1 && names.size === 1 ? 'overlay' : 'side';
    let t0 = Infinity, t1 = -Infinity, step = Infinity;
    for (const run of state.runs) {
      const [a, b] = runTimes(run);
      t0 = Math.min(t0, a); t1 = Math.max(t1, b);
      const T = run.traj.t;
      if (T.length > 1) step = Math.min(step, T[1] - T[0]);
    }
    state.t0 = isFinite(t0) ? t0 : 0; state.t1 = isFinite(t1) ? t1 : 0;
    state.step = isFinite(step) ? step : 0.1;
    state.t = state.live ? state.t1 : state.t0;
    const title = state.runs.map((r) => r.scenario + ' · ' + r.controller).join('  |  ');
    const h = header(title, state.live ? (state.liveEnded ? 'run finished' : 'LIVE: following the run') : '');
    if (back) {
      const b = document.createElement('button');
      b.textContent = '← campaign'; b.onclick = back; h.appendChild(b);
    }
    if (state.runs.length > 1) {
      const sel = document.createElement('select');
      sel.id = 'layout';
      sel.innerHTML = '<option value="overlay">overlaid</option><option value="side">side by side</option>';
      sel.value = state.layout;
      sel.onchange = () => { state.layout = sel.value; buildArenas(); };
      h.appendChild(sel);
    }
    const controls = document.createElement('div');
    controls.id = 'controls';
    controls.innerHTML = '<button id="play">▶ play</button><button id="back" title="one output period back">◀ step</button>' +
      '<button id="fwd" title="one output period on">step ▶</button><label>speed <select id="speed">' +
      [0.25, 0.5, 1, 2, 4, 8, 16, 32].map((s) => '<option value="' + s + '"' + (s === 1 ? ' selected' : '') + '>' + s + '×</option>').join('') +
      '</select></label><input id="slider" type="range"><span id="time" class="time"></span>';
    app.appendChild(controls);
    const ro = document.createElement('div'); ro.id = 'readout'; app.appendChild(ro);
    const arenas = document.createElement('div'); arenas.id = 'arenas'; app.appendChild(arenas);
    const links = document.createElement('div'); links.className = 'links'; app.appendChild(links);
    const plots = document.createElement('div'); plots.id = 'plots'; app.appendChild(plots);
    document.getElementById('play').onclick = () => setPlaying(!state.playing);
    document.getElementById('back').onclick = () => { setPlaying(false); setTime(Math.ceil((state.t - state.t0) / state.step - 1 - 1e-6) * state.step + state.t0, true); };
    document.getElementById('fwd').onclick = () => { setPlaying(false); setTime(Math.floor((state.t - state.t0) / state.step + 1 + 1e-6) * state.step + state.t0, true); };
    document.getElementById('speed').onchange = (e) => { state.speed = parseFloat(e.target.value); };
    document.getElementById('slider').oninput = (e) => { setPlaying(false); setTime(parseFloat(e.target.value), true); };
    if (CONFIG.served && !state.live) {
      links.innerHTML = state.runs.map((r) => escapeHtml(r.label) + ': ' + ['summary.json', 'events.csv', 'trajectory.csv', 'timeseries.csv', 'scenario.yaml']
        .map((f) => '<a href="' + r.files + f + '">' + f + '</a>').join('')).join('<br>');
    }
    buildArenas();
    state.plotsPending = true;  // after the first frame of the arena
    requestDraw();
  }
  function buildArenas() {
    const box = document.getElementById('arenas');
    box.innerHTML = '';
    if (state.layout === 'overlay' && state.runs.length > 1) {
      state.views = [new ArenaView(box, state.runs, 'overlaid (robot bodies in the run\'s plot colour; trails of the 2nd, 3rd run dashed): ' + state.runs.map((r) => r.label).join(', '))];
    } else {
      state.views = state.runs.map((r) => new ArenaView(box, [r], r.label + ' · ' + r.scenario + ' · ' + r.dir));
    }
    requestDraw();
  }
  function buildPlots() {
    const box = document.getElementById('plots');
    box.innerHTML = '';
    state.charts = [];
    const model = state.runs.length > 1 ? state.overlay : state.runs[0].plots;
    if (!model) return;
    const width = Math.max(420, Math.floor((box.clientWidth - 24) / Math.max(1, Math.floor(box.clientWidth / 470)))) - 10;
    for (const plot of model.plots) {
      if (!plot.series.length) continue;
      state.charts.push(makeChart(box, model, plot, width));
    }
    moveCursors();
  }
  window.addEventListener('resize', () => { for (const v of state.views) v.resize(); if (state.runs.length) buildPlots(); requestDraw(); });

  // Campaign: the cells with success rates and Wilson intervals, sortable; a click opens a cell's runs.
  function showCampaign(data, cellData) {
    const c = data.campaign;
    state.views = []; state.charts = []; state.runs = [];
    header('campaign ' + c.name + ' · ' + c.cells.length + ' cells × ' + c.runs_per_cell + ' runs · plan ' + c.hash);
    const box = document.createElement('div'); box.id = 'campaign'; app.appendChild(box);
    const cols = [['cell', (x) => x.cell], ...c.axes.map((a, i) => [a, (x) => x.values[i]]),
      ['runs', (x) => x.runs], ['successes', (x) => x.successes], ['success rate', (x) => x.success_rate],
      ['95 % interval', (x) => x.wilson_low], ['failed', (x) => x.failed], ['converged', (x) => x.converged],
      ['collisions', (x) => x.collisions], ['median least pair distance (m)', (x) => x.min_pair_distance_median]];
    let sortCol = 0, asc = true;
    const table = document.createElement('table');
    box.appendChild(table);
    const render = () => {
      const rows = c.cells.slice().sort((a, b) => {
        const va = cols[sortCol][1](a), vb = cols[sortCol][1](b);
        const na = parseFloat(va), nb = parseFloat(vb);
        const d = !isNaN(na) && !isNaN(nb) ? na - nb : String(va).localeCompare(String(vb));
        return asc ? d : -d;
      });
      table.innerHTML = '<thead><tr>' + cols.map((col, i) => '<th data-col="' + i + '" class="' + (i === sortCol ? (asc ? 'sorted-asc' : 'sorted-desc') : '') + '">' + escapeHtml(col[0]) + '</th>').join('') + '</tr></thead><tbody>' +
        rows.map((x) => '<tr data-cell="' + x.cell + '"><td>' + x.cell + '</td>' + x.values.map((v) => '<td>' + escapeHtml(v) + '</td>').join('') +
          '<td>' + x.runs + '</td><td>' + x.successes + '</td><td>' + (100 * x.success_rate).toFixed(0) + ' %<span class="bar" style="width:' + Math.round(60 * x.success_rate) + 'px"></span></td>' +
          '<td>' + (100 * x.wilson_low).toFixed(0) + ' – ' + (100 * x.wilson_high).toFixed(0) + ' %</td><td>' + x.failed + '</td><td>' + x.converged + '</td><td>' + x.collisions + '</td><td>' +
          fmt(x.min_pair_distance_median) + '</td></tr>').join('') + '</tbody>';
      table.querySelectorAll('th').forEach((th) => { th.onclick = () => { const i = +th.dataset.col; asc = i === sortCol ? !asc : true; sortCol = i; render(); }; });
      table.querySelectorAll('tbody tr').forEach((tr) => { tr.onclick = () => openCell(+tr.dataset.cell); });
    };
    const openCell = async (cell) => {
      try {
        const runs = cellData ? cellData[cell] : await fetchJson('data/cell/' + cell + '.json');
        showRuns(runs, () => showCampaign(data, cellData));
        api.openedCell = cell;
      } catch (e) { fail(e); }
    };
    api.openCell = openCell;
    render();
    const note = document.createElement('p');
    note.textContent = 'Click a column to sort, a row to open its runs. Success: status ok, converged, no collision or contact.';
    box.appendChild(note);
  }

  // ---------------------------------------------------------------------------------------------
  // Live: the scene first, then one event per output sample, then "end" (the finished run).
  function startLive() {
    state.live = true;
    api.liveReady = false;  // true once the server was told the scene is drawn (announceReady)
    const handlers = {};
    const es = { addEventListener: (name, f) => { handlers[name] = f; }, closed: false, close() { this.closed = true; } };
    let run = null, pendingPlots = false, lastPlotMs = 0;
    es.addEventListener('scene', (e) => {
      // The first event, and again when the run starts over (a Python Simulation's reset()).
      const m = JSON.parse(e.data);
      run = { label: m.label, scenario: m.scenario, controller: m.controller, dir: m.dir || '', scene: m.scene, events: [], jumps: [],
              traj: { n: m.scene.robots.length, t: [], x: [], y: [], th: [], v: [], w: [], wl: [], wr: [] }, series: { t_s: [], V: [], min_pair_distance_m: [] } };
      run.plots = livePlots(run);
      state.follow = true;
      state.readyPending = true;
      showRuns({ runs: [run] });
      api.liveScenes = (api.liveScenes || 0) + 1;
    });
    es.addEventListener('samples', (e) => {
      if (!run) return;
      const batch = decodeArrays(JSON.parse(e.data));
      if (!batch.n) return;
      appendBatch(run, batch);
      const last = batch.t[batch.n - 1];
      const wasAtEnd = state.follow;
      state.t1 = last;
      state.t0 = run.traj.t[0];
      if (wasAtEnd && !state.playing) state.t = last;
      api.liveSamples = (api.liveSamples || 0) + batch.n;
      if (!api.liveLog) api.liveLog = [];
      api.liveLog.push({ wall: performance.now(), t1: last, t: state.t });
      // The plots are redrawn whole (uPlot), which costs in proportion to the samples so far: at
      // most once a second, and then no more than 5 % of the page's time.
      if (!pendingPlots) { pendingPlots = true; setTimeout(() => { pendingPlots = false; lastPlotMs = refreshLivePlots(run); }, Math.max(1000, 20 * lastPlotMs)); }
      requestDraw();
    });
    es.addEventListener('end', async (e) => {
      es.close();
      state.liveEnded = true;
      api.liveEnded = true;
      api.liveEndWall = performance.now();
      let dataFollows = true;
      try { dataFollows = JSON.parse(e.data).data !== false; } catch (err) { /* an older server: {} */ }
      if (!dataFollows) {
        // No run folder (a Python Simulation closed): keep what was sent, plots brought up to date.
        if (run) updateLivePlots(run);
        const note = document.querySelector('header .note');
        if (note) note.textContent = 'the simulation was closed';
        requestDraw();
        return;
      }
      try {
        const data = await fetchJson('data.json');
        const t = state.t, follow = state.follow;
        showRuns(data);
        setTime(follow ? state.t1 : t);
      } catch (err) { api.errors.push(String(err)); }
    });
    document.addEventListener('visibilitychange', () => { if (!document.hidden && run && !state.liveEnded) { updateLivePlots(run); requestDraw(); } });
    readEvents('live', (name, data) => {
      if (handlers[name]) handlers[name]({ data });
      return !es.closed;
    }).catch((err) => { if (!state.liveEnded) { api.liveError = true; api.errors.push(String(err)); } });
  }
  // Server-sent events read with fetch (the page's own parser: Chromium's EventSource took most of
  // the page's time on a fast run's stream). on(name, data) per event; false from it stops reading.
  async function readEvents(url, on) {
    const res = await fetch(url, { cache: 'no-store' });
    if (!res.ok || !res.body) throw new Error('live: ' + url + ': HTTP ' + res.status);
    const reader = res.body.getReader(), dec = new TextDecoder();
    let buf = '';
    for (;;) {
      const { value, done } = await reader.read();
      if (done) return;
      buf += dec.decode(value, { stream: true });
      let i;
      while ((i = buf.indexOf('\n\n')) >= 0) {
        const block = buf.slice(0, i);
        buf = buf.slice(i + 2);
        let name = '', data = '';
        for (const line of block.split('\n')) {
          if (line.startsWith('event: ')) name = line.slice(7);
          else if (line.startsWith('data: ')) data += (data ? '\n' : '') + line.slice(6);
        }
        if (name && on(name, data) === false) { reader.cancel().catch(() => {}); return; }
      }
    }
  }
  // A batch of samples (columns of typed arrays, live_observer.hpp) appended to the run: each
  // column grows in a typed array of doubling capacity, the run's arrays are views of its start.
  const liveBuffers = new WeakMap();
  function appendColumn(store, key, chunk) {
    if (!liveBuffers.has(store)) liveBuffers.set(store, {});
    const bufs = liveBuffers.get(store);
    const old = store[key], len = old ? old.length : 0;
    let buf = bufs[key];
    if (!buf || buf.length < len + chunk.length) {
      buf = new chunk.constructor(Math.max(1024, 2 * (len + chunk.length)));
      if (old) buf.set(old);
      bufs[key] = buf;
    }
    buf.set(chunk, len);
    store[key] = buf.subarray(0, len + chunk.length);
  }
  function appendBatch(run, b) {
    const tr = run.traj;
    appendColumn(tr, 't', b.t);
    for (const key of ['x', 'y', 'th', 'v', 'w', 'ax', 'ay']) if (b[key]) appendColumn(tr, key, b[key]);
    appendColumn(run.series, 't_s', b.t);
    for (const [k, v] of Object.entries(b.series)) appendColumn(run.series, k, v);
  }
  function livePlots(run) {
    return { xs: [run.series.t_s], plots: [
      { id: 'V', title: 'V(t) (live)', x_label: 'time t (s)', y_label: 'V (log scale)', y_log: true, refs: [], series: [{ name: 'V', color: '#1f4e9a', x: 0, y: run.series.V }] },
      { id: 'distances', title: 'least pair distance (live)', x_label: 'time t (s)', y_label: 'distance (m)', y_log: false, refs: [], series: [{ name: 'least pair distance', color: '#1f4e9a', x: 0, y: run.series.min_pair_distance_m }] },
    ] };
  }
  // The live plots brought up to date (their arrays are replaced as they grow): once a second.
  function updateLivePlots(run) {
    const m = run.plots;
    m.xs[0] = run.series.t_s;
    m.plots[0].series[0].y = run.series.V;
    m.plots[1].series[0].y = run.series.min_pair_distance_m;
    if (!state.charts.length && !state.plotsPending) buildPlots();
    for (const c of state.charts) c.u.setData(plotData(c.model, c.plot, c.plot.y_log).data);
    moveCursors();
  }
  function refreshLivePlots(run) {
    if (state.liveEnded) return 0;
    if (document.hidden) return 0;  // no drawing while hidden (nor arena frames: no animation frames then)
    const t0 = performance.now();
    updateLivePlots(run);
    return performance.now() - t0;
  }

  // ---------------------------------------------------------------------------------------------
  function fail(e) {
    api.errors.push(String(e && e.stack || e));
    const d = document.createElement('div'); d.className = 'error'; d.textContent = 'hybridnav view: ' + (e && e.message || e);
    app.appendChild(d);
  }
  api.setTime = (t) => { setPlaying(false); setTime(t, true); };
  api.time = () => state.t;
  api.range = () => [state.t0, state.t1];
  api.play = (speed) => { if (speed) state.speed = speed; api.frameTimes = []; api.drawTimes = []; setPlaying(true); };
  api.pause = () => setPlaying(false);
  api.playing = () => state.playing;
  api.positions = (ri) => { const run = state.runs[ri || 0]; const t = clampT(run, state.t); const out = []; for (let i = 0; i < run.traj.n; i++) out.push(poseAt(run, i, t)); return out; };
  api.runLabels = () => state.runs.map((r) => r.label);
  api.layout = () => state.layout;
  api.views = () => state.views.length;
  api.robotScreen = (ri, i) => { const v = state.views[0]; const tf = v.transform(); const p = poseAt(state.runs[ri], i, clampT(state.runs[ri], state.t)); const r = v.canvas.getBoundingClientRect(); return { x: r.left + tf.X(p.ax), y: r.top + tf.Y(p.ay) }; };
  async function main() {
    try {
      let data = embeddedData();
      if (!data && CONFIG.live) { startLive(); api.ready = true; return; }
      if (!data) data = window.HYBRIDNAV_DATA ? decodeArrays(await window.HYBRIDNAV_DATA) : await fetchJson('data.json');
      api.dataMs = performance.now();
      if (data.kind === 'campaign') showCampaign(data, data.cells_data || null);
      else showRuns(data);
      api.ready = true;
    } catch (e) { fail(e); api.ready = true; }
  }
  main();
})();
