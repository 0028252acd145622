// The replay viewer in a real headless browser (Debian's Chromium, software WebGL),
// driven by playwright-core against pages that `wingman simulate` and `wingman eval`
// wrote. Run by ctest (Viewer.Browser) with:
//   WINGMAN_BINARY   the wingman executable
//   WINGMAN_TEST_OUT a folder for the replays, screenshots and figures (under build/)
//   CHROMIUM         the browser (default /usr/bin/chromium)
import { after, before, describe, it } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { launchChromium } from '../chromium.mjs';

const binary = process.env.WINGMAN_BINARY;
const out = process.env.WINGMAN_TEST_OUT;
if (!binary || !out) throw new Error('set WINGMAN_BINARY and WINGMAN_TEST_OUT (ctest does)');
const shots = join(out, 'screenshots');
mkdirSync(shots, { recursive: true });

function wingman(...args) {
  execFileSync(binary, args, { stdio: ['ignore', 'ignore', 'inherit'], timeout: 120000 });
}

/// trajectory.csv as {uav: [{t, x, y, z, alive}]}.
function readTrajectory(path) {
  const [header, ...lines] = readFileSync(path, 'utf8').trim().split('\n');
  const col = Object.fromEntries(header.split(',').map((h, i) => [h, i]));
  const rows = {};
  for (const line of lines) {
    const f = line.split(',');
    (rows[f[col.uav]] ??= []).push({
      t: Number(f[col.t_s]), x: Number(f[col.x_m]), y: Number(f[col.y_m]), z: Number(f[col.z_m]),
      alive: f[col.alive] === '1',
    });
  }
  return rows;
}

let browser;
const opened = [];

/// Opens a page from file:// with every other request refused; collects console errors.
async function open(file, name) {
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const problems = [];
  const requests = [];
  page.on('console', (m) => m.type() === 'error' && problems.push(`console: ${m.text()}`));
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  await page.route('**/*', (route) => {
    const url = route.request().url();
    requests.push(url);
    return url.startsWith('file://') ? route.continue() : route.abort();
  });
  const started = Date.now();
  await page.goto(pathToFileURL(file).href);
  await page.waitForFunction(() => document.documentElement.dataset.replayReady === '1', null, { timeout: 30000 });
  const loadMs = Date.now() - started;
  const entry = { page, problems, requests, loadMs, name };
  opened.push(entry);
  return entry;
}

async function shot(entry, label) {
  await entry.page.screenshot({ path: join(shots, `${entry.name}-${label}.png`) });
}

/// Luminance variance of what the WebGL canvas shows now.
function canvasVariance(page, selector = '.wm-scene canvas') {
  return page.evaluate((sel) => {
    const gl = document.querySelector(sel);
    const c = document.createElement('canvas');
    c.width = gl.width;
    c.height = gl.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(gl, 0, 0);
    const px = ctx.getImageData(0, 0, c.width, c.height).data;
    let sum = 0;
    let sq = 0;
    const n = px.length / 4;
    for (let i = 0; i < px.length; i += 4) {
      const y = 0.299 * px[i] + 0.587 * px[i + 1] + 0.114 * px[i + 2];
      sum += y;
      sq += y * y;
    }
    return sq / n - (sum / n) ** 2;
  }, selector);
}

const dir3v2 = join(out, '3v2');
const dirEval = join(out, 'eval');

before(async () => {
  // a 3v2 engagement of the paper's Table I team (roles and targets to label) with removals on
  // both sides, and a small eval
  wingman('simulate', '--scenario', '3v2', '--red', 'team-paper', '--blue', 'matrix', '--seed', '9055',
    '--time-limit', '300', '--out', dir3v2);
  wingman('eval', '--scenarios', '2v1,2v2', '--time-limits', '60', '--episodes', '2', '--seed', '41',
    '--red', 'team-paper', '--blue', 'matrix', '--out', dirEval);
  browser = await launchChromium();
});

after(async () => {
  if (browser) await browser.close();
});

describe('replay.html written by wingman simulate', () => {
  it('loads from file:// with the network blocked and no console error', async () => {
    const e = await open(join(dir3v2, 'replay.html'), 'simulate-load');
    await shot(e, 'loaded');
    assert.deepEqual(e.problems, []);
    assert.ok(e.requests.every((u) => u.startsWith('file://')), `requests beyond the file: ${e.requests}`);
    const summary = JSON.parse(readFileSync(join(dir3v2, 'summary.json'), 'utf8'));
    const state = await e.page.evaluate(() => window.replay.state());
    assert.equal(state.duration, summary.duration_s);
    assert.deepEqual(state.uavs.map((u) => u.name), ['red0', 'red1', 'red2', 'blue0', 'blue1']);
    const figures = {
      bytes: statSync(join(dir3v2, 'replay.html')).size,
      load_to_ready_ms: e.loadMs,
      first_frame_ms: await e.page.evaluate(() => window.replay.firstFrameMs),
    };
    writeFileSync(join(out, 'figures.json'), JSON.stringify(figures, null, 2) + '\n');
  });

  it('paints the scene (the canvas is not blank)', async () => {
    const e = await open(join(dir3v2, 'replay.html'), 'simulate-paint');
    const variance = await canvasVariance(e.page);
    await shot(e, 'painted');
    assert.ok(variance > 20, `canvas luminance variance ${variance.toFixed(2)}: looks blank`);
    // for contrast, a WebGL canvas cleared to the scene's background: the check can fail
    await e.page.evaluate(() => {
      const c = document.createElement('canvas');
      c.id = 'blank';
      c.width = 400;
      c.height = 300;
      document.body.appendChild(c);
      const gl = c.getContext('webgl', { preserveDrawingBuffer: true });
      gl.clearColor(0.957, 0.965, 0.973, 1);
      gl.clear(gl.COLOR_BUFFER_BIT);
    });
    const blank = await canvasVariance(e.page, '#blank');
    assert.ok(blank <= 20, `a blank canvas measured ${blank}`);
  });

  it('puts every UAV where trajectory.csv says, and removed ones are gone', async () => {
    const e = await open(join(dir3v2, 'replay.html'), 'simulate-seek');
    const trajectory = readTrajectory(join(dir3v2, 'trajectory.csv'));
    const summary = JSON.parse(readFileSync(join(dir3v2, 'summary.json'), 'utf8'));
    const removedAt = Object.fromEntries(summary.events.map((ev) => [ev.target, ev.t_s]));
    assert.ok(Object.keys(removedAt).length >= 2, 'the engagement should remove UAVs');
    const times = [...new Set(Object.values(trajectory).flat().map((r) => r.t))].sort((a, b) => a - b);
    const sample = times.filter((_, i) => i % 7 === 0).concat(times[times.length - 1]);
    let checked = 0;
    for (const t of sample) {
      const state = await e.page.evaluate((time) => window.replay.seek(time), t);
      assert.equal(state.time, Math.min(t, state.duration));
      for (const u of state.uavs) {
        const row = trajectory[u.name].find((r) => r.t === t);
        const gone = removedAt[u.name] !== undefined && t >= removedAt[u.name];
        assert.equal(u.visible, !gone, `${u.name} at t=${t}: visible ${u.visible}, removed at ${removedAt[u.name]}`);
        if (!row) {
          assert.ok(gone, `${u.name} has no row at t=${t} but was not removed`);
          continue;
        }
        if (!row.alive) continue;
        const d = Math.hypot(u.x - row.x, u.y - row.y, u.z - row.z);
        assert.ok(d < 1, `${u.name} at t=${t}: drawn ${d.toFixed(3)} m from trajectory.csv`);
        ++checked;
      }
    }
    assert.ok(checked > 50, `only ${checked} positions checked`);
    await e.page.evaluate((t) => window.replay.seek(t), Math.max(...Object.values(removedAt)) + 0.05);
    await shot(e, 'after-removals');
  });

  it('moves the time to an event when it is clicked, and play advances the time', async () => {
    const e = await open(join(dir3v2, 'replay.html'), 'simulate-controls');
    const events = await e.page.evaluate(() => window.replay.data().events);
    await e.page.locator('.wm-event').nth(1).click();
    let state = await e.page.evaluate(() => window.replay.state());
    assert.equal(state.time, events[1].t_s);
    await shot(e, 'event-clicked');
    await e.page.evaluate(() => window.replay.seek(10));
    await e.page.locator('.wm-speed').selectOption('4');
    await e.page.locator('.wm-play').click();
    await e.page.waitForTimeout(600);
    state = await e.page.evaluate(() => window.replay.state());
    assert.ok(state.playing && state.time > 10.5, `time ${state.time} after playing 0.6 s at 4x`);
    await e.page.locator('.wm-play').click();
    state = await e.page.evaluate(() => window.replay.state());
    assert.equal(state.playing, false);
    const paused = state.time;
    await e.page.waitForTimeout(200);
    assert.equal((await e.page.evaluate(() => window.replay.state())).time, paused);
  });

  it('answers the keyboard: space plays and pauses, arrows step and change the speed', async () => {
    const e = await open(join(dir3v2, 'replay.html'), 'simulate-keys');
    await e.page.evaluate(() => window.replay.seek(20));
    await e.page.locator('.wm-scene canvas').click();
    await e.page.keyboard.press('ArrowRight');
    assert.equal((await e.page.evaluate(() => window.replay.state())).time, 21);
    await e.page.keyboard.press('Shift+ArrowLeft');
    assert.equal((await e.page.evaluate(() => window.replay.state())).time, 11);
    await e.page.keyboard.press('ArrowUp');
    assert.equal((await e.page.evaluate(() => window.replay.state())).speed, 2);
    await e.page.keyboard.press(' ');
    assert.equal((await e.page.evaluate(() => window.replay.state())).playing, true);
    await e.page.keyboard.press(' ');
    assert.equal((await e.page.evaluate(() => window.replay.state())).playing, false);
  });

  it('shows roles and targets, the interception cone, and follows a UAV', async () => {
    const e = await open(join(dir3v2, 'replay.html'), 'simulate-labels');
    const state = await e.page.evaluate(() => window.replay.seek(5));
    const roles = state.uavs.filter((u) => u.team === 'red').map((u) => u.role);
    assert.ok(roles.every((r) => r === 'pursuit' || r === 'bait'), `red roles ${roles}`);
    const labels = await e.page.locator('.wm-label').allTextContents();
    assert.ok(labels.some((l) => /red\d · (pursuit|bait) → blue\d/.test(l)), `labels ${labels}`);
    assert.equal((await e.page.evaluate(() => window.replay.state())).coneVisible, false);
    await e.page.locator('.wm-cone').selectOption('1');
    let s = await e.page.evaluate(() => window.replay.state());
    assert.equal(s.cone, 1);
    assert.equal(s.coneVisible, true);
    const before = await canvasVariance(e.page);
    await e.page.locator('.wm-follow').selectOption('1');
    s = await e.page.evaluate(() => window.replay.state());
    assert.equal(s.follow, 1);
    await shot(e, 'cone-follow');
    assert.notEqual(await canvasVariance(e.page), before);  // the camera moved to red1
    // the cone goes with its UAV: gone once red0's cone is asked for after red0's removal
    const removal = (await e.page.evaluate(() => window.replay.data().events)).find((ev) => ev.target === 0);
    await e.page.evaluate((t) => window.replay.seek(t + 1), removal.t_s);
    await e.page.locator('.wm-cone').selectOption('0');
    assert.equal((await e.page.evaluate(() => window.replay.state())).coneVisible, false);
  });
});

describe('report.html written by wingman eval', () => {
  it('holds the tables and one replay per scenario', async () => {
    const e = await open(join(dirEval, 'report.html'), 'eval-report');
    assert.deepEqual(e.problems, []);
    const rows = await e.page.locator('#wingman-report table').first().locator('tbody tr').count();
    assert.equal(rows, 2);
    assert.deepEqual(await e.page.evaluate(() => window.replay.names), ['2v1', '2v2']);
    const state = await e.page.evaluate(() => window.replay.select('2v2'));
    assert.equal(state.name, '2v2');
    assert.equal(state.uavs.length, 4);
    const trajectory = readTrajectory(join(dirEval, '2v2', 'trajectory.csv'));
    const moved = await e.page.evaluate(() => window.replay.seek(30));
    const row = trajectory.blue0.find((r) => r.t === 10);
    assert.ok(row && row.alive, 'blue0 should fly at 10 s');
    const drawn = (await e.page.evaluate(() => window.replay.seek(10))).uavs.find((u) => u.name === 'blue0');
    assert.ok(Math.hypot(drawn.x - row.x, drawn.y - row.y, drawn.z - row.z) < 1);
    assert.equal(moved.time, 30);
    await shot(e, 'second-tab');
    for (const s of ['2v1', '2v2']) statSync(join(dirEval, s, 'replay.html'));
  });
});
