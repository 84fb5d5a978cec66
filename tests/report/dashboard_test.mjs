// The live dashboard as a person watches it: `ribo-master run --dashboard` on loopback, its page
// open in headless Chromium (Debian's chromium through playwright-core, as the report page's
// test). The number of points must grow while the sweep runs. The master is then killed
// (SIGKILL) and the page must say so and keep its points. After `resume` on the same address it
// must go on to the end with no point twice, and its last points must be the run CSVs' best
// fitness so far, averaged over runs, to the last bit.
//   node dashboard_test.mjs --master PATH --node-modules DIR [--screenshots DIR]
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';

import { master, screenshots, chromium, chromiumPath } from './browser_setup.mjs';

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

// Until `test` gives something true, polling; fails saying what it waited for.
async function Until(what, seconds, test) {
  const end = Date.now() + seconds * 1000;
  for (;;) {
    const value = await test();
    if (value) return value;
    if (Date.now() > end) throw new Error(`waited ${seconds} s for ${what}`);
    await sleep(250);
  }
}

function FreePort() {
  return new Promise((resolve, reject) => {
    const server = net.createServer();
    server.once('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      server.close(() => resolve(port));
    });
  });
}

// A master process with its log kept; `ended` settles with its exit code or signal.
function Start(args, log) {
  const child = spawn(master, args, { stdio: ['ignore', 'ignore', fs.openSync(log, 'a')] });
  child.ended = new Promise((resolve) => child.on('exit', (code, signal) => resolve({ code, signal })));
  return child;
}

// Each treatment's mean over runs of the best fitness so far, generation by generation, from the
// run CSVs, summed in run order as the master does.
function CurvesFromCsvs(out, treatments) {
  const curves = {};
  for (const t of treatments) {
    const dir = path.join(out, 'runs', t);
    const runs = fs.readdirSync(dir).filter((f) => /^run-\d+\.csv$/.test(f)).sort();
    const series = runs.map((f) => {
      const rows = fs.readFileSync(path.join(dir, f), 'utf8').trim().split('\n');
      const column = rows[0].split(',').indexOf('best_fitness');
      let best = -Infinity;
      return rows.slice(1).map((row) => (best = Math.max(best, Number(row.split(',')[column]))));
    });
    const generations = Math.min(...series.map((s) => s.length));
    curves[t] = [];
    for (let g = 0; g < generations; ++g) {
      let sum = 0;
      for (const s of series) sum += s[g];
      curves[t].push(sum / series.length);
    }
  }
  return curves;
}

const work = fs.mkdtempSync(path.join(os.tmpdir(), 'ribo-dashboard-'));
const children = [];
let browser = null;
try {
  const sweep = path.join(work, 'sweep.txtpb');
  const treatments = ['60x30', '60x10'];
  const generations = 30;
  fs.writeFileSync(sweep, `name: "dashboard-test"
base_seed: 11
generations: ${generations}
runs_per_treatment: 2
defaults { neat { population_size: 12 } }
treatment { name: "60x30" ribbon { segments: 60 motor_spacing: 30 } }
treatment { name: "60x10" ribbon { segments: 60 motor_spacing: 10 } }
`);
  const out = path.join(work, 'out');
  const log = path.join(work, 'master.log');
  const port = await FreePort();
  const url = `http://127.0.0.1:${port}`;
  // Two runs at a time, so that the kill finds runs not yet started as well as runs half done.
  const shared = ['--quiet', '--local-workers', '2', '--max-active-runs', '2',
                  '--metrics-bind', `127.0.0.1:${port}`, '--dashboard'];
  let first = Start(['run', sweep, '--out', out, ...shared], log);
  children.push(first);
  await Until('the dashboard to answer', 60, async () => {
    try {
      return (await fetch(`${url}/readyz`)).ok;
    } catch {
      return false;
    }
  });

  browser = await chromium.launch({ executablePath: chromiumPath, args: ['--no-sandbox'] });
  const tab = await browser.newPage();
  const errors = [];
  tab.on('pageerror', (e) => errors.push(String(e)));
  tab.on('console', (m) => { if (m.type() === 'error' && !m.text().includes('Failed to load')) errors.push(m.text()); });
  await tab.goto(`${url}/`);
  const points = () => tab.$$eval('#curves circle', (c) => c.map((e) => e.dataset.key));

  const early = (await Until('a few points', 120, async () => {
    const p = await points();
    return p.length >= 4 ? p : null;
  })).length;
  const grown = (await Until('more points', 120, async () => {
    const p = await points();
    return p.length > early ? p : null;
  })).length;
  assert.ok(grown > early);
  const status = await tab.textContent('#status');
  assert.match(status, /^running: \d+ of 4 runs done, \d+ of 120 run-generations/, status);
  assert.match(status, /2 workers/, status);

  first.kill('SIGKILL');
  const killed = await first.ended;
  assert.equal(killed.signal, 'SIGKILL', 'the sweep ended before the master was killed');
  const away = await Until('the page to say the master is away', 30, async () => {
    const text = await tab.textContent('#status');
    return text.includes('unreachable') ? text : null;
  });
  assert.match(away, /the master is unreachable since/);
  const before = await points();
  assert.ok(before.length >= grown, `the page lost points while the master was away`);
  assert.ok(before.length < treatments.length * generations, 'the sweep ended before the kill');

  const second = Start(['resume', out, ...shared], log);
  children.push(second);
  const ended = await second.ended;
  assert.deepEqual(ended, { code: 0, signal: null }, `resume failed: ${fs.readFileSync(log, 'utf8').slice(-2000)}`);
  // The master serves its last view until it exits; the page may have polled it or not. Either
  // way it has what the resumed master served while the sweep ran.
  const final = await Until('the page to show the second master', 30, async () => {
    const r = await tab.evaluate(() => window.riboDashboard);
    return r.epochs.includes(2) ? r : null;
  });
  assert.deepEqual(final.epochs, [1, 2]);

  // Every point once; the done sweep's points are every treatment's every generation.
  await Until('every point drawn', 30, async () => (await points()).length === treatments.length * generations);
  const keys = await points();
  assert.equal(new Set(keys).size, keys.length, 'a point is drawn twice');
  for (const key of before) assert.ok(keys.includes(key), `${key} was drawn before the kill, not after`);

  const drawn = await tab.evaluate(() => window.riboDashboard.points());
  const expected = CurvesFromCsvs(out, treatments);
  for (const t of treatments) {
    const mine = drawn.filter((p) => p.treatment === t).sort((a, b) => a.generation - b.generation);
    assert.equal(mine.length, generations, `${t}: ${mine.length} points`);
    mine.forEach((p, g) => {
      assert.equal(p.generation, g);
      assert.equal(p.runs, 2, `${t} generation ${g}: ${p.runs} runs`);
      assert.equal(p.mean, expected[t][g], `${t} generation ${g}: ${p.mean} against the CSVs' ${expected[t][g]}`);
    });
  }
  const rows = await tab.$$eval('#treatments tbody tr', (r) => r.map((row) => row.dataset.treatment));
  assert.deepEqual(rows, treatments);
  if (screenshots) {
    fs.mkdirSync(screenshots, { recursive: true });
    await tab.screenshot({ path: path.join(screenshots, 'dashboard.png'), fullPage: true });
  }
  assert.deepEqual(errors, [], `the page logged errors: ${errors.join('\n')}`);
  console.log(`dashboard: ${early} points, then ${grown}; ${before.length} kept through the kill; ` +
              `${keys.length} at the end, each once, equal to the run CSVs`);
} finally {
  if (browser) await browser.close();
  for (const child of children) if (child.exitCode === null && child.signalCode === null) child.kill('SIGKILL');
  fs.rmSync(work, { recursive: true, force: true });
}
