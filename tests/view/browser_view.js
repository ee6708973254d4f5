// The browser view in a real browser: Debian's chromium, headless, driven by playwright-core.
// Usage: node browser_view.js HYBRIDNAV NODE_MODULES OUT_DIR [CASE...]
// Cases: run (slider at 20 s = trajectory.csv, plot cursors, plot click, robot hover),
// overlay (three controllers), campaign (cells, sort, open), live (--live, byte-identical results),
// html (--html file from disk), python (Simulation(live=True), reset, exit; then
// Robotarium(show_figure=True) without a display, Ctrl-C). Exits 77 (skipped) when chromium or
// playwright-core is absent (the python cases also when the Python module is: HYBRIDNAV_PYTHONPATH).
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const http = require('http');
const { spawn, execFileSync } = require('child_process');

const [hybridnav, nodeModules, outDir, ...only] = process.argv.slice(2);
const CHROMIUM = process.env.HYBRIDNAV_CHROMIUM || '/usr/bin/chromium';
function skip(why) { console.log('SKIPPED: ' + why); process.exit(77); }
if (!hybridnav || !nodeModules || !outDir) { console.error('usage: node browser_view.js HYBRIDNAV NODE_MODULES OUT_DIR [CASE...]'); process.exit(2); }
if (!fs.existsSync(CHROMIUM)) skip(CHROMIUM + ' is missing (Debian package chromium; scripts/install-deps.sh installs it)');
let chromium;
try { ({ chromium } = require(path.resolve(nodeModules, 'playwright-core'))); } catch (e) {
  skip('playwright-core is missing from ' + nodeModules + ' (scripts/install-deps.sh runs npm ci in view/web)');
}
const repo = path.resolve(__dirname, '..', '..');
fs.rmSync(outDir, { recursive: true, force: true });
fs.mkdirSync(outDir, { recursive: true });

function run(args) { return execFileSync(hybridnav, args, { cwd: repo, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] }); }
function assert(cond, what) { if (!cond) throw new Error('assertion failed: ' + what); }
// trajectory.csv at its sample time nearest to t: {t, poses: [{x, y, theta}] by robot}.
function trajectoryAt(dir, t) {
  const lines = fs.readFileSync(path.join(dir, 'trajectory.csv'), 'utf8').trim().split('\n');
  const head = lines[0].split(',');
  const c = (n) => head.indexOf(n);
  const rows = lines.slice(1).map((l) => l.split(','));
  let best = Infinity;
  for (const f of rows) { const tt = parseFloat(f[c('t_s')]); if (Math.abs(tt - t) < Math.abs(best - t)) best = tt; }
  const poses = [];
  for (const f of rows) {
    if (parseFloat(f[c('t_s')]) === best) poses[parseInt(f[c('robot')], 10) - 1] = { x: +f[c('x_m')], y: +f[c('y_m')], theta: +f[c('theta_rad')] };
  }
  return { t: best, poses };
}
// Starts `hybridnav ARGS`, resolves with {proc, url} once it prints its address.
function serve(args) {
  return new Promise((resolve, reject) => {
    const proc = spawn(hybridnav, args, { cwd: repo, stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '', err = '';
    const timer = setTimeout(() => reject(new Error('no address within 60 s: ' + out + err)), 60000);
    proc.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/[0-9.]+:\d+\//);
      if (m) { clearTimeout(timer); resolve({ proc, url: m[0], output: () => out + err }); }
    });
    proc.stderr.on('data', (d) => { err += d; });
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error('hybridnav ' + args.join(' ') + ' exited ' + code + ': ' + out + err)); });
  });
}
// The status of a raw request (the path sent exactly as given).
function raw(url, method, p) {
  const u = new URL(url);
  return new Promise((resolve, reject) => {
    const req = http.request({ host: u.hostname, port: u.port, method, path: p }, (res) => { res.resume(); resolve(res.statusCode); });
    req.on('error', reject);
    req.end(method === 'GET' ? undefined : 'x');
  });
}
// Starts a Python script of this folder (HYBRIDNAV_PYTHON, PYTHONPATH=HYBRIDNAV_PYTHONPATH) that
// prints a live page's address; resolves with {proc, url, lines (stdout so far), output()} then.
function python(script, args) {
  return new Promise((resolve, reject) => {
    const env = { ...process.env, PYTHONPATH: process.env.HYBRIDNAV_PYTHONPATH, MPLBACKEND: 'Agg' };
    delete env.DISPLAY; delete env.WAYLAND_DISPLAY;
    const proc = spawn(process.env.HYBRIDNAV_PYTHON || 'python3', [path.join(__dirname, script), ...args], { cwd: repo, env, stdio: ['pipe', 'pipe', 'pipe'] });
    let out = '', err = '', done = false;
    const timer = setTimeout(() => reject(new Error('no address within 60 s: ' + out + err)), 60000);
    proc.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (m && !done) { done = true; clearTimeout(timer); resolve({ proc, url: m[0], stdout: () => out, output: () => out + err }); }
    });
    proc.stderr.on('data', (d) => { err += d; });
    proc.on('exit', (code, sig) => { proc.exitInfo = { code, sig }; if (!done) { clearTimeout(timer); reject(new Error(script + ' exited ' + code + ': ' + out + err)); } });
  });
}
function waitFor(cond, ms, what) {
  return new Promise((resolve, reject) => {
    const t0 = Date.now();
    const poll = () => { const v = cond(); if (v) return resolve(v); if (Date.now() - t0 > ms) return reject(new Error('timed out: ' + what)); setTimeout(poll, 20); };
    poll();
  });
}
function exited(proc, ms) {
  return waitFor(() => proc.exitInfo, ms, 'the Python process ends within ' + ms + ' ms');
}
// A live page of a Python script: time advances while it steps and ends at its last trajectory row.
async function followPython(context, errors, name, script, args) {
  if (!process.env.HYBRIDNAV_PYTHONPATH) skip('the Python module is not built (HYBRIDNAV_PYTHONPATH unset)');
  const py = await python(script, args);
  try {
    const page = await context.newPage();
    page.on('console', (m) => { if (m.type() === 'error') errors.push(name + ': console: ' + m.text()); });
    page.on('pageerror', (e) => errors.push(name + ': page error: ' + (e.stack || e.message)));
    await page.goto(py.url);
    await page.waitForFunction(() => window.hybridnav && window.hybridnav.ready && window.hybridnav.liveScenes >= 1, null, { timeout: 30000 });
    py.proc.stdin.write('go\n');
    const line = await waitFor(() => (py.stdout().match(/stepped (\S+)/) || [])[1], 60000, script + ' steps: ' + py.output());
    const last = parseFloat(line);
    await page.waitForFunction((t) => Math.abs(window.hybridnav.range()[1] - t) < 1e-9, last, { timeout: 10000 }).catch(() => {});
    const end = await page.evaluate(() => ({ t1: window.hybridnav.range()[1], t: window.hybridnav.time(), log: window.hybridnav.liveLog || [], scenes: window.hybridnav.liveScenes }));
    await page.screenshot({ path: path.join(outDir, name + '_live.png'), fullPage: true });
    const log = end.log;
    assert(log.length >= 3 && log[log.length - 1].wall - log[0].wall > 300, name + ': samples arrived over time: ' + JSON.stringify(log.slice(0, 4)));
    assert(Math.abs(end.t1 - last) < 1e-9 && Math.abs(end.t - last) < 1e-9, name + ': the page ends at the last stepped time ' + last + ': ' + JSON.stringify({ t1: end.t1, t: end.t }));
    return { py, page, end, last, log };
  } catch (e) { py.proc.kill('SIGKILL'); throw e; }
}

function stop(server) { return new Promise((resolve) => { server.proc.removeAllListeners('exit'); server.proc.on('exit', resolve); server.proc.kill('SIGTERM'); }); }

async function openPage(context, url, errors) {
  const page = await context.newPage();
  page.on('console', (m) => { if (m.type() === 'error') errors.push(url + ': console: ' + m.text()); });
  page.on('pageerror', (e) => errors.push(url + ': page error: ' + e.message));
  await page.goto(url);
  await page.waitForFunction(() => window.hybridnav && window.hybridnav.ready, null, { timeout: 30000 });
  return page;
}
async function checkPositions(page, dir, t, what) {
  const sample = trajectoryAt(dir, t);
  assert(Math.abs(sample.t - t) < 0.06, what + ': trajectory.csv has no sample near ' + t + ' s (nearest ' + sample.t + ')');
  await page.evaluate((tt) => window.hybridnav.setTime(tt), sample.t);
  const shown = await page.evaluate(() => window.hybridnav.positions(0));
  const expected = sample.poses;
  assert(expected.length > 0 && shown.length === expected.length, what + ': ' + expected.length + ' robots in trajectory.csv at ' + t + ' s, page has ' + shown.length);
  for (let i = 0; i < expected.length; i++) {
    const d = Math.hypot(shown[i].x - expected[i].x, shown[i].y - expected[i].y);
    assert(d <= 1e-3, what + ': robot ' + (i + 1) + ' is ' + d + ' m from trajectory.csv at ' + t + ' s');
  }
  return expected.length;
}

// Robotarium(show_figure=True) without a display: the live page follows its iterations; Ctrl-C ends it.
async function robotariumLive(context, errors) {
  const { py, page, last, log } = await followPython(context, errors, 'robotarium', 'live_robotarium.py', []);
  assert(last > 2.9 && last < 3.0, '90 iterations of 0.033 s: ' + last);
  // Ctrl-C still works: KeyboardInterrupt ends the script promptly, the server stops at exit.
  const t0 = Date.now();
  py.proc.kill('SIGINT');
  const info = await exited(py.proc, 5000);
  assert(/KeyboardInterrupt/.test(py.output()), 'Ctrl-C raised KeyboardInterrupt: ' + JSON.stringify(info) + ' ' + py.output());
  await page.waitForFunction(() => window.hybridnav.liveEnded, null, { timeout: 5000 });
  await page.waitForTimeout(300);
  await page.close();
  return 'Robotarium(show_figure=True): ' + log.length + ' arrivals, ended at ' + last + ' s; Ctrl-C ended it in ' + (Date.now() - t0) + ' ms';
}

const cases = {
  async run(context, errors) {
    const dir = path.join(outDir, 'exp3');
    run(['run', 'scenarios/paper/experiment3.yaml', '--out', dir, '--quiet', '--set', 'timing.duration_s=25', '--set', 'snapshots.times_s=[]']);
    const server = await serve(['view', dir]);
    try {
      const page = await openPage(context, server.url, errors);
      await page.waitForFunction(() => window.hybridnav.plotsReadyMs, null, { timeout: 30000 });
      const n = await checkPositions(page, dir, 20, 'slider at 20 s');
      // The slider itself moves the time too.
      await page.$eval('#slider', (s) => { s.value = '20'; s.dispatchEvent(new Event('input')); });
      assert(Math.abs(await page.evaluate(() => window.hybridnav.time()) - 20) < 1e-9, 'the slider input sets t = 20 s');
      await page.waitForTimeout(100);
      const cursors = await page.evaluate(() => window.hybridnav.plotCursorTimes());
      const ids = await page.evaluate(() => window.hybridnav.plotIds());
      assert(ids.includes('V') && ids.includes('distances') && ids.includes('wheels'), 'V, distance and wheel plots: ' + ids);
      for (const c of cursors) assert(Math.abs(c - 20) < 0.1, 'a plot cursor at ' + c + ' s, not 20 s');
      const text = await page.textContent('#readout');
      assert(/V = /.test(text) && /least pair distance = /.test(text) && /k = \(/.test(text), 'readout shows V, distance and k: ' + text);
      await page.screenshot({ path: path.join(outDir, 'run_t20.png'), fullPage: true });
      // A click on a plot moves the time: at 25 % of the V plot's width.
      const over = await page.$('.plot[data-plot="V"] .u-over');
      const box = await over.boundingBox();
      await page.mouse.click(box.x + 0.25 * box.width, box.y + box.height / 2);
      const t = await page.evaluate(() => window.hybridnav.time());
      assert(t > 2 && t < 12, 'clicking the V plot at a quarter of its width moved t to ' + t);
      const slider = await page.$eval('#slider', (s) => parseFloat(s.value));
      assert(Math.abs(slider - t) < 1e-6, 'the slider follows the click: ' + slider + ' vs ' + t);
      // Hovering a robot shows its pose and nearest neighbour.
      await page.evaluate(() => window.hybridnav.setTime(20));
      const at = await page.evaluate(() => window.hybridnav.robotScreen(0, 0));
      await page.mouse.move(at.x, at.y);
      await page.waitForSelector('.tooltip', { state: 'visible' });
      const tip = await page.textContent('.tooltip');
      assert(/robot 1/.test(tip) && /P = \(/.test(tip) && /nearest: robot/.test(tip) && /wheels L/.test(tip), 'robot tooltip: ' + tip);
      await page.screenshot({ path: path.join(outDir, 'run_hover.png') });
      // Play advances time.
      await page.evaluate(() => { window.hybridnav.setTime(0); window.hybridnav.play(8); });
      await page.waitForTimeout(400);
      assert(await page.evaluate(() => window.hybridnav.time()) > 0.5, 'play advances the time');
      await page.evaluate(() => window.hybridnav.pause());
      // Read-only: other methods and paths out of the folder are refused (raw requests: a browser
      // would normalise the dots itself).
      fs.symlinkSync('/etc/hostname', path.join(dir, 'link-out'));
      fs.symlinkSync('summary.json', path.join(dir, 'link-in'));
      const probes = {
        get: await raw(server.url, 'GET', '/files/0/summary.json'),
        link_in: await raw(server.url, 'GET', '/files/0/link-in'),
        post: await raw(server.url, 'POST', '/data.json'), put: await raw(server.url, 'PUT', '/files/0/summary.json'),
        del: await raw(server.url, 'DELETE', '/files/0/summary.json'),
        dots: await raw(server.url, 'GET', '/files/0/../../../etc/passwd'),
        encoded: await raw(server.url, 'GET', '/files/0/%2e%2e/%2E%2E/etc/passwd'),
        encoded_slash: await raw(server.url, 'GET', '/files/0/..%2f..%2fetc%2fpasswd'),
        absolute: await raw(server.url, 'GET', '/files/0//etc/passwd'),
        link_out: await raw(server.url, 'GET', '/files/0/link-out'),
        other_folder: await raw(server.url, 'GET', '/files/1/summary.json'),
      };
      const want = { get: 200, link_in: 200, post: 405, put: 405, del: 405, dots: 403, encoded: 403, encoded_slash: 403, absolute: 404, link_out: 404, other_folder: 404 };
      assert(JSON.stringify(probes) === JSON.stringify(want), 'server answers ' + JSON.stringify(probes) + ', expected ' + JSON.stringify(want));
      await page.close();
      return n + ' robots within 1 mm at 20 s; ' + cursors.length + ' plot cursors at 20 s; click -> t = ' + t.toFixed(2) + ' s; refusals ' + JSON.stringify(probes);
    } finally { await stop(server); }
  },

  async overlay(context, errors) {
    const dirs = [];
    for (const c of ['hybrid', 'barrier_certificate', 'orca']) {
      const dir = path.join(outDir, 'swap-' + c);
      run(['run', 'scenarios/baselines/swap4.yaml', '--mode', 'kinematic', '--out', dir, '--quiet', '--set', 'controller.type=' + c, '--set', 'timing.duration_s=12', '--set', 'snapshots.times_s=[]']);
      dirs.push(dir);
    }
    const server = await serve(['view', ...dirs]);
    try {
      const page = await openPage(context, server.url, errors);
      assert(await page.evaluate(() => window.hybridnav.layout()) === 'overlay', 'three runs of one scenario are overlaid');
      assert(await page.evaluate(() => window.hybridnav.views()) === 1, 'one arena for the overlay');
      const labels = await page.evaluate(() => window.hybridnav.runLabels());
      assert(labels.length === 3, 'three runs: ' + labels);
      const t6 = trajectoryAt(dirs[0], 6).t;
      await page.evaluate((tt) => window.hybridnav.setTime(tt), t6);
      for (let k = 0; k < 3; k++) {
        const shown = await page.evaluate((kk) => window.hybridnav.positions(kk), k);
        const exp = trajectoryAt(dirs[k], t6).poses;
        for (let i = 0; i < exp.length; i++) assert(Math.hypot(shown[i].x - exp[i].x, shown[i].y - exp[i].y) <= 1e-3, 'overlay run ' + k + ' robot ' + i);
      }
      await page.screenshot({ path: path.join(outDir, 'overlay.png'), fullPage: true });
      await page.selectOption('#layout', 'side');
      assert(await page.evaluate(() => window.hybridnav.views()) === 3, 'side by side: three arenas');
      await page.screenshot({ path: path.join(outDir, 'side_by_side.png'), fullPage: true });
      await page.close();
      return 'runs ' + labels.join(', ') + ' overlaid and side by side';
    } finally { await stop(server); }
  },

  async campaign(context, errors) {
    const dir = path.join(outDir, 'campaign');
    run(['sweep', 'scenarios/paper/example3.yaml', '--mode', 'kinematic', '--set', 'snapshots.times_s=[]', '--set', 'timing.duration_s=8',
         '--set', 'controller.mu=0.01,0.05', '--perturb-poses', '0.05', '--runs', '2', '--seed', '7', '--out', dir, '--quiet', '-j', '1']);
    const server = await serve(['view', dir]);
    try {
      const page = await openPage(context, server.url, errors);
      const rows = await page.$$eval('#campaign tbody tr', (trs) => trs.map((tr) => tr.dataset.cell));
      assert(rows.length === 2, 'two cells listed: ' + rows);
      const header = await page.$$eval('#campaign th', (ths) => ths.map((th) => th.textContent));
      assert(header.includes('controller.mu') && header.some((h) => /success rate/.test(h)) && header.some((h) => /interval/.test(h)), 'columns ' + header);
      await page.click('#campaign th[data-col="0"]');  // sort by cell, descending now
      const sorted = await page.$$eval('#campaign tbody tr', (trs) => trs.map((tr) => tr.dataset.cell));
      assert(sorted[0] === '1', 'sorted descending by cell: ' + sorted);
      await page.screenshot({ path: path.join(outDir, 'campaign.png'), fullPage: true });
      await page.click('#campaign tbody tr[data-cell="1"]');
      await page.waitForFunction(() => window.hybridnav.openedCell === 1);
      const labels = await page.evaluate(() => window.hybridnav.runLabels());
      assert(labels.length === 2, 'cell 1 opens its 2 runs: ' + labels);
      await page.screenshot({ path: path.join(outDir, 'campaign_cell.png'), fullPage: true });
      await page.close();
      return rows.length + ' cells, cell 1 opened with ' + labels.length + ' runs';
    } finally { await stop(server); }
  },

  async live(context, errors) {
    const plain = path.join(outDir, 'live-plain'), live = path.join(outDir, 'live');
    const args = ['scenarios/paper/experiment3.yaml', '--quiet', '--set', 'timing.duration_s=300', '--set', 'snapshots.times_s=[]'];
    run(['run', ...args, '--out', plain]);
    const page = await context.newPage();
    page.on('console', (m) => { if (m.type() === 'error') errors.push('live: console: ' + m.text()); });
    page.on('pageerror', (e) => errors.push('live: page error: ' + e.message));
    const server = await serve(['run', ...args, '--out', live, '--live', '--live-wait', '30']);
    try {
      await page.goto(server.url);
      await page.waitForFunction(() => window.hybridnav && window.hybridnav.ready && window.hybridnav.liveSamples > 0, null, { timeout: 30000 });
      await page.screenshot({ path: path.join(outDir, 'live_running.png'), fullPage: true });
      await page.waitForFunction(() => window.hybridnav.liveEnded && window.hybridnav.range()[1] > 0, null, { timeout: 60000 });
      await page.waitForTimeout(500);
      const end = await page.evaluate(() => ({ t1: window.hybridnav.range()[1], t: window.hybridnav.time(), log: window.hybridnav.liveLog, endWall: window.hybridnav.liveEndWall }));
      // The samples came while the run ran: over a second or more of wall time, the newest time
      // growing, the page's time following it.
      const log = end.log;
      assert(log.length >= 4 && log[log.length - 1].wall - log[0].wall > 300, 'samples arrived over time: ' + JSON.stringify(log.slice(0, 5)));
      for (let i = 1; i < log.length; i++) assert(log[i].t1 > log[i - 1].t1, 'the newest time grows');
      assert(log[0].t1 < 150, 'the first samples arrived early in the run: ' + log[0].t1);
      assert(Math.abs(end.t1 - 300) < 0.11 && Math.abs(end.t - end.t1) < 1e-6, 'the live page ends at the run\'s duration: ' + JSON.stringify({ t1: end.t1, t: end.t }));
      const first = log[0], second = log[Math.floor(log.length / 2)];
      const summary = JSON.parse(fs.readFileSync(path.join(live, 'summary.json'), 'utf8'));
      await page.screenshot({ path: path.join(outDir, 'live_done.png'), fullPage: true });
      for (const f of ['trajectory.csv', 'events.csv', 'timeseries.csv']) {
        assert(fs.readFileSync(path.join(plain, f)).equals(fs.readFileSync(path.join(live, f))), f + ' is byte-identical with and without --live');
      }
      await page.close();
      return 'live: newest t ' + first.t1.toFixed(1) + ' s, ' + ((second.wall - first.wall) / 1000).toFixed(2) + ' s later ' + second.t1.toFixed(1) + ' s (' + log.length + ' arrivals over ' + ((log[log.length - 1].wall - first.wall) / 1000).toFixed(2) + ' s)' +
        ', ended at ' + end.t1 + ' s; real-time factor ' + summary.real_time_factor.toFixed(0) + '; outputs byte-identical';
    } finally { await stop(server); }
  },

  async python(context, errors) {
    const { py, page, end, last, log } = await followPython(context, errors, 'python', 'live_simulation.py', ['scenarios/paper/experiment3.yaml']);
    // reset() started the page over: two scenes, and the times after the second one grow from 0 to 2 s.
    assert(end.scenes === 2, 'reset() starts the page over (' + end.scenes + ' scenes)');
    assert(last > 1.8 && last < 2.0 + 1e-9, 'the last trajectory row is the second run\'s: ' + last);
    // Interpreter exit (no close()): the server stops at exit, the page keeps the run, no hang.
    const t0 = Date.now();
    py.proc.stdin.end();
    const info = await exited(py.proc, 5000);
    assert(info.code === 0, 'the script exits 0 (' + JSON.stringify(info) + '): ' + py.output());
    await page.waitForFunction(() => window.hybridnav.liveEnded, null, { timeout: 5000 });
    assert(Math.abs(await page.evaluate(() => window.hybridnav.range()[1]) - last) < 1e-9, 'the page keeps the run after the exit');
    await page.close();
    const what = 'Simulation(live=True): ' + log.length + ' arrivals over ' + ((log[log.length - 1].wall - log[0].wall) / 1000).toFixed(2) + ' s, ended at ' + last + ' s after a reset, exit in ' + (Date.now() - t0) + ' ms';
    return what + '; ' + await robotariumLive(context, errors);
  },

  async html(context, errors) {
    const dir = path.join(outDir, 'exp3-html');
    run(['run', 'scenarios/paper/experiment3.yaml', '--out', dir, '--quiet', '--set', 'timing.duration_s=21', '--set', 'snapshots.times_s=[]']);
    const file = path.join(outDir, 'exp3.html');
    run(['view', dir, '--html', file]);
    // Offline: every request other than the file itself is refused.
    const page = await context.newPage();
    const requests = [];
    await page.route('**/*', (route) => { requests.push(route.request().url()); return route.request().url().startsWith('file:') ? route.continue() : route.abort(); });
    page.on('console', (m) => { if (m.type() === 'error') errors.push('html: console: ' + m.text()); });
    page.on('pageerror', (e) => errors.push('html: page error: ' + e.message));
    await page.goto('file://' + file);
    await page.waitForFunction(() => window.hybridnav && window.hybridnav.ready);
    const n = await checkPositions(page, dir, 20, '--html file at 20 s');
    assert(requests.every((u) => u.startsWith('file:')), 'the file loads nothing else: ' + requests);
    await page.screenshot({ path: path.join(outDir, 'html_t20.png'), fullPage: true });
    await page.close();
    return n + ' robots within 1 mm at 20 s from ' + path.basename(file) + ' (' + Math.round(fs.statSync(file).size / 1024) + ' kB, no network)';
  },
};

(async () => {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'hybridnav-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM, headless: true, viewport: { width: 1400, height: 1000 },
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
           '--disable-component-update', '--disable-sync'],
  });
  let failed = 0;
  try {
    for (const [name, fn] of Object.entries(cases)) {
      if (only.length && !only.includes(name)) continue;
      const errors = [];
      const t0 = Date.now();
      try {
        const what = await fn(context, errors);
        if (errors.length) throw new Error('the browser reported errors:\n  ' + errors.join('\n  '));
        console.log('ok ' + name + ' (' + ((Date.now() - t0) / 1000).toFixed(1) + ' s): ' + what);
      } catch (e) {
        failed++;
        console.log('FAILED ' + name + ': ' + (e && e.stack || e));
      }
    }
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  console.log('screenshots in ' + outDir);
  process.exit(failed ? 1 : 0);
})();
