// The browser view's figures, in headless chromium (not a ctest: run by hand, figures in docs/view.md):
//   open  - Experiment 3's 400 s run: `hybridnav view` start to its address (the page data built),
//           and page load to the first drawn frame;
//   play  - circle100 (100 robots, 300 s): frame intervals and draw times measured in the page while
//           it plays;
//   live  - the real-time factor of `hybridnav run --live` against a plain run, N = 3 (Experiment 3)
//           and N = 20 (circle20), medians of REPEAT alternating plain / live pairs (after one
//           pair not counted), a page following the live run from its first sample.
// Usage: node bench/view_page.js build/hybridnav [open] [play] [live]   (WORK=/tmp/hybridnav-bench-view)
//   live with BASE=OTHER_BINARY: that binary's live runs too, in the same rounds (plain, live, base
//   live, in turn), to compare two builds on a shared machine.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawn, execFileSync } = require('child_process');
const repo = path.resolve(__dirname, '..');
const { chromium } = require(path.join(repo, 'view/web/node_modules/playwright-core'));
const [hybridnavArg, ...which] = process.argv.slice(2);
const hybridnav = path.resolve(hybridnavArg || 'build/hybridnav');
const work = process.env.WORK || path.join(os.tmpdir(), 'hybridnav-bench-view');
const REPEAT = parseInt(process.env.REPEAT || '3', 10);
fs.mkdirSync(work, { recursive: true });
const want = (w) => !which.length || which.includes(w);

function runOnce(args) { execFileSync(hybridnav, args, { cwd: repo, stdio: ['ignore', 'ignore', 'inherit'] }); }
function ensureRun(name, scenario, extra) {
  const dir = path.join(work, name);
  if (!fs.existsSync(path.join(dir, 'summary.json'))) runOnce(['run', scenario, '--out', dir, '--force', '--quiet', '--set', 'snapshots.times_s=[]', ...(extra || [])]);
  return dir;
}
function serve(args, binary) {
  const t0 = Date.now();
  return new Promise((resolve, reject) => {
    const proc = spawn(binary || hybridnav, args, { cwd: repo, stdio: ['ignore', 'pipe', 'inherit'] });
    let out = '';
    proc.stdout.on('data', (d) => { out += d; const m = out.match(/http:\/\/[0-9.]+:\d+\//); if (m) resolve({ proc, url: m[0], readyMs: Date.now() - t0 }); });
    proc.on('exit', (c) => reject(new Error('exited ' + c)));
  });
}
function stop(s) { return new Promise((r) => { s.proc.removeAllListeners('exit'); s.proc.on('exit', r); s.proc.kill('SIGTERM'); }); }
// CPU seconds (user + system) of every chromium process of this profile, and of a process's threads.
function ticks(stat) { const f = stat.slice(stat.lastIndexOf(')') + 2).split(' '); return (+f[11] + +f[12]) / 100; }
function cpuOf(profile) {
  let sum = 0;
  for (const pid of fs.readdirSync('/proc').filter((d) => /^\d+$/.test(d))) {
    try { if (fs.readFileSync('/proc/' + pid + '/cmdline', 'utf8').includes(profile)) sum += ticks(fs.readFileSync('/proc/' + pid + '/stat', 'utf8')); } catch (e) { /* gone */ }
  }
  return sum;
}
function threadCpu(pid) {
  let main = 0, others = 0;
  for (const tid of fs.readdirSync('/proc/' + pid + '/task')) {
    const c = ticks(fs.readFileSync('/proc/' + pid + '/task/' + tid + '/stat', 'utf8'));
    if (+tid === pid) main += c; else others += c;
  }
  return { main, others };
}
const median = (a) => { const b = a.slice().sort((x, y) => x - y); return b[Math.floor(b.length / 2)]; };
const pct = (a, p) => { const b = a.slice().sort((x, y) => x - y); return b[Math.min(b.length - 1, Math.floor(p * b.length))]; };

(async () => {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'hybridnav-bench-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium', headless: true, viewport: { width: 1400, height: 1000 },
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  try {
    if (want('open')) {
      const dir = ensureRun('experiment3', 'scenarios/paper/experiment3.yaml');
      const ready = [], first = [];
      for (let i = 0; i < REPEAT; i++) {
        const s = await serve(['view', dir]);
        const page = await context.newPage();
        await page.goto(s.url);
        await page.waitForFunction(() => window.hybridnav && window.hybridnav.firstFrameMs !== null);
        const f = await page.evaluate(() => window.hybridnav.firstFrameMs);
        ready.push(s.readyMs); first.push(f);
        await page.close();
        await stop(s);
      }
      const size = execFileSync('du', ['-sk', path.join(dir, 'trajectory.csv')]).toString().split('\t')[0];
      console.log('open experiment3 400 s (trajectory.csv ' + size + ' kB): hybridnav view to its address ' + median(ready) + ' ms (median of ' + REPEAT + '), page load to first drawn frame ' + median(first).toFixed(0) + ' ms (' + first.map((x) => x.toFixed(0)).join(', ') + ')');
    }
    if (want('play')) {
      const dir = ensureRun('circle100', 'scenarios/scaling/circle100.yaml');
      const s = await serve(['view', dir]);
      const page = await context.newPage();
      await page.goto(s.url);
      await page.waitForFunction(() => window.hybridnav && window.hybridnav.firstFrameMs !== null);
      const first = await page.evaluate(() => window.hybridnav.firstFrameMs);
      const result = {};
      for (const [label, from] of [['start', 0], ['late (long trails)', 250]]) {
        await page.evaluate((t) => { window.hybridnav.setTime(t); window.hybridnav.play(1); }, from);
        await page.waitForTimeout(5000);
        result[label] = await page.evaluate(() => { window.hybridnav.pause(); return { frames: window.hybridnav.frameTimes.slice(1), draws: window.hybridnav.drawTimes.slice(1) }; });
      }
      await page.close();
      await stop(s);
      console.log('play circle100 (100 robots, 300 s; page load to first frame ' + first.toFixed(0) + ' ms, ' + s.readyMs + ' ms to the address):');
      for (const [label, r] of Object.entries(result)) {
        const f = r.frames, d = r.draws;
        console.log('  ' + label + ': ' + f.length + ' frames in 5 s = ' + (1000 * f.length / f.reduce((a, b) => a + b, 0)).toFixed(1) + ' fps; frame interval median ' + median(f).toFixed(1) + ' ms, p95 ' + pct(f, 0.95).toFixed(1) + ' ms, max ' + Math.max(...f).toFixed(1) +
          ' ms; draw time median ' + median(d).toFixed(2) + ' ms, p95 ' + pct(d, 0.95).toFixed(2) + ' ms, max ' + Math.max(...d).toFixed(2) + ' ms');
      }
    }
    if (want('live')) {
      // The page opens before the run starts (--live-wait: the run starts when the page has drawn
      // the scene, GET /live/ready; its load is not counted) unless LIVE_OPEN=during (the page then
      // loads while the run runs). Plain and live runs alternate (the machine is shared), REPEAT
      // pairs, starting with either in turn. The page is watched by polling every 100 ms, not on
      // every animation frame (Playwright's default keeps a frame loop going that no user has).
      const during = process.env.LIVE_OPEN === 'during';
      const poll = { polling: 100, timeout: 300000 };
      const ticking = () => { const h = window.hybridnav; return h && h.firstFrameMs !== null && (h.liveReady === undefined ? h.liveScenes >= 1 || h.liveSamples > 0 : h.liveReady) || (h && h.liveEnded); };
      for (const [name, scenario, extra] of [['N = 3 (experiment3, physics, 400 s)', 'scenarios/paper/experiment3.yaml', []],
                                             ['N = 20 (circle20, kinematic sampled, 300 s)', 'scenarios/scaling/circle20.yaml', []]]) {
        const plain = [], live = [], browserCpu = [], serverCpu = [], runCpu = [], base = [], baseBrowserCpu = [];
        const plainRun = () => {
          const a = path.join(work, 'plain');
          runOnce(['run', scenario, '--out', a, '--force', '--quiet', '--set', 'snapshots.times_s=[]', ...extra]);
          plain.push(JSON.parse(fs.readFileSync(path.join(a, 'summary.json'))).real_time_factor);
        };
        const liveRun = async (binary) => {
          const b = path.join(work, 'live');
          const page = await context.newPage();
          const s = await serve(['run', scenario, '--out', b, '--force', '--quiet', '--live', ...(during ? [] : ['--live-wait', '30']), '--set', 'snapshots.times_s=[]', ...extra], binary);
          await page.goto(s.url);
          if (!during) await page.waitForFunction(ticking, null, poll);
          const c0 = cpuOf(profile), t0 = Date.now();
          await page.waitForFunction(() => window.hybridnav && window.hybridnav.liveEnded, null, poll);
          const wall = (Date.now() - t0) / 1000;
          (binary ? baseBrowserCpu : browserCpu).push((cpuOf(profile) - c0) / wall);
          if (!binary) {
            const threads = threadCpu(s.proc.pid);
            runCpu.push(threads.main); serverCpu.push(threads.others);
          }
          (binary ? base : live).push(JSON.parse(fs.readFileSync(path.join(b, 'summary.json'))).real_time_factor);
          await page.close();
          await stop(s);
        };
        const baseBinary = process.env.BASE ? path.resolve(process.env.BASE) : null;
        const steps = [plainRun, () => liveRun(null), ...(baseBinary ? [() => liveRun(baseBinary)] : [])];
        // One pair first, not counted: Chromium's first live page of the profile costs it twice
        // the CPU of the next ones.
        plainRun(); await liveRun(null);
        for (const a of [plain, live, browserCpu, serverCpu, runCpu]) a.length = 0;
        for (let i = 0; i < REPEAT; i++) {
          for (let k = 0; k < steps.length; k++) await steps[(i + k) % steps.length]();
        }
        const p = median(plain), l = median(live);
        console.log('live ' + name + (during ? ' (page opened during the run)' : '') + ': real-time factor ' + p.toFixed(1) + ' plain, ' + l.toFixed(1) + ' with --live and a page following (' + (100 * (p - l) / p).toFixed(1) + ' % cost; medians of ' + REPEAT + ' alternating pairs; runs: plain ' + plain.map((x) => x.toFixed(0)).join(', ') + ' / live ' + live.map((x) => x.toFixed(0)).join(', ') + ')' +
          '; chromium CPU ' + browserCpu.map((x) => (100 * x).toFixed(0) + ' %').join(', ') + ' of a core while following; the server\'s threads ' + serverCpu.map((x) => (1000 * x).toFixed(0)).join(', ') + ' ms CPU, the run thread ' + runCpu.map((x) => (1000 * x).toFixed(0)).join(', ') + ' ms; load average ' + os.loadavg().map((x) => x.toFixed(1)).join(' '));
        if (base.length) {
          const q = median(base);
          console.log('  BASE ' + process.env.BASE + ' in the same rounds: ' + q.toFixed(1) + ' with --live (' + (100 * (p - q) / p).toFixed(1) + ' % cost; runs ' + base.map((x) => x.toFixed(0)).join(', ') + '); chromium CPU ' + baseBrowserCpu.map((x) => (100 * x).toFixed(0) + ' %').join(', '));
        }
      }
    }
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
})();
