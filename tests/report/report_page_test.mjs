// The report as a person sees it: a small real sweep, `ribo-master report`, and the page opened
// in headless Chromium (Debian's chromium, started by the test through playwright-core). The page
// must log no errors, show every figure with data and every robot drawing, and its 3D replay
// must draw something: a screenshot of it that is not blank.
//   node report_page_test.mjs --master PATH --node-modules DIR [--screenshots DIR]
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { inflateSync } from 'node:zlib';

import { master, screenshots, chromium, chromiumPath } from './browser_setup.mjs';

// A PNG's pixels as 8-bit RGB (8-bit RGB or RGBA, not interlaced, as Chromium writes them).
function DecodePng(png) {
  let offset = 8;
  let width = 0;
  let height = 0;
  let channels = 0;
  const idat = [];
  while (offset < png.length) {
    const length = png.readUInt32BE(offset);
    const type = png.toString('latin1', offset + 4, offset + 8);
    const data = png.subarray(offset + 8, offset + 8 + length);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      assert.equal(data[8], 8, 'bit depth');
      channels = { 2: 3, 6: 4 }[data[9]];
      assert.ok(channels, `colour type ${data[9]}`);
    } else if (type === 'IDAT') {
      idat.push(data);
    }
    offset += 12 + length;
  }
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const previous = Buffer.alloc(stride);
  const row = Buffer.alloc(stride);
  const rgb = Buffer.alloc(width * height * 3);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let i = 0; i < stride; ++i) {
      const a = i >= channels ? row[i - channels] : 0;
      const b = previous[i];
      const c = i >= channels ? previous[i - channels] : 0;
      let v = line[i];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a);
        const pb = Math.abs(p - b);
        const pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      row[i] = v & 0xff;
    }
    for (let x = 0; x < width; ++x) row.copy(rgb, (y * width + x) * 3, x * channels, x * channels + 3);
    row.copy(previous);
  }
  return { width, height, rgb };
}

function DistinctColours(png) {
  const { rgb } = DecodePng(png);
  const colours = new Set();
  for (let i = 0; i + 2 < rgb.length; i += 3) colours.add(rgb.readUIntBE(i, 3));
  return colours.size;
}

// One frame of a video as 8-bit RGB, decoded by ffmpeg: frame `index`, or the last for -1.
function VideoFrame(file, width, height, index) {
  const raw = execFileSync('ffmpeg', ['-v', 'error', '-i', file, '-f', 'rawvideo', '-pix_fmt',
                                      'rgb24', '-'], { maxBuffer: 1 << 30 });
  const size = width * height * 3;
  const frames = Math.floor(raw.length / size);
  assert.ok(frames > 0, `${file}: no ${width}x${height} frames`);
  const k = index < 0 ? frames - 1 : index;
  return raw.subarray(k * size, (k + 1) * size);
}

// The mean difference of two RGB pictures of one size, per channel, 0 to 255.
function MeanDifference(a, b) {
  assert.equal(a.length, b.length, 'pictures of different sizes');
  let sum = 0;
  for (let i = 0; i < a.length; ++i) sum += Math.abs(a[i] - b[i]);
  return sum / a.length;
}

const work = fs.mkdtempSync(path.join(os.tmpdir(), 'ribo-report-'));
try {
  // Two ribbons with the collision rule on and off (Fig. 7), a variable-length one (lengths), all
  // on rough ground, so that the replay carries a terrain for the viewer to draw. Walks of 300
  // steps keep the videos short.
  const sweep = path.join(work, 'sweep.txtpb');
  fs.writeFileSync(sweep, `name: "report-test"
base_seed: 5
generations: 3
runs_per_treatment: 3
defaults { neat { population_size: 12 } simulation { terrain: ROUGH rough_amplitude_m: 0.05 steps: 300 } }
treatment { name: "60x30" ribbon { segments: 60 motor_spacing: 30 } }
treatment { name: "60x30-off" ribbon { segments: 60 motor_spacing: 30 collision_mode: COLLISIONS_OFF } }
treatment { name: "var-x30" ribbon { variable { min_segments: 60 max_segments: 120 } motor_spacing: 30 } }
`);
  // Claims of this sweep's own (on its rough ground): one of each kind, and one whose treatment
  // it lacks.
  fs.writeFileSync(path.join(work, 'claims.txtpb'), `name: "report-test-claims"
treatment { id: "on" ribbon { segments: 60 motor_spacing: 30 } simulation { terrain: ROUGH rough_amplitude_m: 0.05 steps: 300 } }
treatment { id: "off" ribbon { segments: 60 motor_spacing: 30 collision_mode: COLLISIONS_OFF } simulation { terrain: ROUGH rough_amplitude_m: 0.05 steps: 300 } }
treatment { id: "var" ribbon { variable { min_segments: 60 max_segments: 120 } motor_spacing: 30 } simulation { terrain: ROUGH rough_amplitude_m: 0.05 steps: 300 } }
treatment { id: "long" ribbon { segments: 300 motor_spacing: 30 } simulation { terrain: ROUGH rough_amplitude_m: 0.05 steps: 300 } }
claim { id: "off-not-worse" statement: "collisions off is not worse"
        comparisons { comparison { first: "off" second: "on" expect: NOT_LESS } } }
claim { id: "var-picks-60" statement: "variable length builds 60 segments"
        length_share { treatments: "var" segments: 60 } }
claim { id: "on-rejects-few" statement: "the fold check rejects most of generation 0"
        fold_collision_share { treatments: "on" } }
claim { id: "long-below-on" statement: "300 segments is worse"
        comparisons { comparison { first: "on" second: "long" expect: GREATER } } }
`);
  const out = path.join(work, 'out');
  execFileSync(master, ['run', sweep, '--out', out, '--quiet', '--local-workers', '2'],
               { stdio: 'inherit' });
  // A relative sweep directory, as the README writes it: the tools the report runs (gnuplot,
  // the replay) work in other directories and must still find their files.
  const printed = execFileSync(master, ['report', 'out', '--claims', 'claims.txtpb', '--videos'],
                               { cwd: work, encoding: 'utf8' }).trim();
  const page = path.resolve(work, printed);
  assert.equal(page, path.join(out, 'report', 'index.html'));
  for (const file of ['report.json', 'final-best.csv', 'curves.csv', 'comparisons.csv',
                      'lengths.csv', 'replay.json', 'figures/fig5-final-best.svg',
                      'figures/fig6-best-over-evaluations.svg', 'figures/fig7-collisions.svg',
                      'figures/lengths-chosen.svg', 'figures/fig9-folding.svg', 'claims.csv',
                      'claims-budget.csv', 'figures/claims-budget.svg',
                      'figures/claims-budget.gp', 'videos/60x30-run-00.mp4',
                      'gallery/var-x30-run-02.gif']) {
    assert.ok(fs.existsSync(path.join(out, 'report', file)), `report/${file} is missing`);
  }

  // claims.csv: a row per test of each claim; the missing treatment named; the budget curve has
  // a row per generation of each test.
  const claimRows = fs.readFileSync(path.join(out, 'report', 'claims.csv'), 'utf8').trim()
    .split('\n').slice(1);
  assert.deepEqual(claimRows.map((r) => r.split(',')[0]),
                   ['off-not-worse', 'var-picks-60', 'on-rejects-few', 'long-below-on']);
  assert.ok(claimRows[3].startsWith('long-below-on,not in this sweep,'), claimRows[3]);
  assert.ok(claimRows[3].includes('"long"'), claimRows[3]);
  const budgetRows = fs.readFileSync(path.join(out, 'report', 'claims-budget.csv'), 'utf8').trim()
    .split('\n').slice(1);
  assert.equal(budgetRows.length, 3 * 3, 'three checkable claims at three generations');
  // Without claims, none of their files or sections.
  const bare = path.join(work, 'bare');
  fs.cpSync(out, bare, { recursive: true });
  fs.rmSync(path.join(bare, 'report'), { recursive: true });
  execFileSync(master, ['report', bare, '--no-claims', '--no-replay'], { encoding: 'utf8' });
  assert.ok(!fs.existsSync(path.join(bare, 'report', 'claims.csv')));
  assert.ok(!fs.readFileSync(path.join(bare, 'report', 'index.html'), 'utf8').includes('id="claims"'));
  // A claims file with a typo names its line.
  let typo = '';
  try {
    fs.writeFileSync(path.join(work, 'typo.txtpb'), 'claim { id: "x" statment: "y" }\n');
    execFileSync(master, ['report', bare, '--claims', path.join(work, 'typo.txtpb')],
                 { encoding: 'utf8', stdio: 'pipe' });
  } catch (error) {
    typo = error.stderr;
    assert.equal(error.status, 2);
  }
  assert.ok(typo.includes('typo.txtpb:1:') && typo.includes('statment'), typo);

  const browser = await chromium.launch({
    executablePath: chromiumPath,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  try {
    const tab = await browser.newPage({ viewport: { width: 1200, height: 900 } });
    const problems = [];
    tab.on('console', (message) => {
      if (message.type() === 'error') problems.push(`console: ${message.text()}`);
    });
    tab.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
    tab.on('requestfailed', (request) => problems.push(`failed to load ${request.url()}`));
    tab.on('request', (request) => {
      if (!request.url().startsWith('file:') && !request.url().startsWith('data:')) {
        problems.push(`network fetch: ${request.url()}`);
      }
    });
    await tab.goto(`file://${page}`, { waitUntil: 'load' });
    await tab.waitForFunction(() => window.riboReplay && window.riboReplay.drawn > 10,
                              null, { timeout: 60000 });

    // Every chart is an inline SVG with plotted data (gnuplot draws data as paths).
    const charts = await tab.$$eval('figure.chart', (figures) => figures.map((f) => ({
      name: f.dataset.figure, paths: f.querySelectorAll('svg path').length })));
    const names = charts.map((c) => c.name).sort();
    assert.deepEqual(names, ['claims-budget', 'fig5-final-best', 'fig6-best-over-evaluations',
                             'fig7-collisions', 'lengths-chosen']);
    for (const chart of charts) assert.ok(chart.paths > 10, `${chart.name}: no data drawn`);

    // Every run's best robot is drawn, and the folding figure too.
    const images = await tab.$$eval('img', (all) => all.map((i) => ({
      src: i.getAttribute('src'), width: i.naturalWidth })));
    assert.equal(images.filter((i) => i.src.startsWith('gallery/')).length, 2 * 9);
    // With --videos, each robot's looping thumbnail, which leads to its video.
    const thumbnails = await tab.$$eval('.gallery a.video', (all) => all.map((a) => ({
      href: a.getAttribute('href'), src: a.querySelector('img').getAttribute('src'),
      width: a.querySelector('img').naturalWidth })));
    assert.equal(thumbnails.length, 9);
    for (const t of thumbnails) {
      assert.ok(t.src.endsWith('.gif') && t.width === 240, `${t.src}: ${t.width} px wide`);
      assert.ok(fs.existsSync(path.join(out, 'report', t.href)), `${t.href} is missing`);
    }
    for (const image of images) assert.ok(image.width > 0, `${image.src} did not load`);
    assert.ok(images.some((i) => i.src === 'figures/fig9-folding.svg'));

    const claims = await tab.$$eval('#claims tr[data-claim]', (r) => r.map((row) => ({
      id: row.dataset.claim, verdict: row.lastElementChild.className })));
    assert.deepEqual(claims.map((c) => c.id),
                     ['off-not-worse', 'var-picks-60', 'on-rejects-few', 'long-below-on']);
    assert.equal(claims[3].verdict, 'not-in-this-sweep');
    // Each claim links to the figure that shows it, and the link leads to a figure on the page.
    const links = await tab.$$eval('#claims tr[data-claim]', (r) => r.map((row) => {
      const a = row.querySelector('a.figure-link');
      if (!a) return null;
      const target = document.querySelector(a.getAttribute('href'));
      return target ? target.dataset.figure : `missing ${a.getAttribute('href')}`;
    }));
    assert.deepEqual(links, ['fig7-collisions', 'lengths-chosen', null, null]);

    // What a reader sees first: a line with the best treatment, the budget and the claims.
    const summary = await tab.$eval('p.summary', (p) => p.textContent);
    assert.match(summary, /^Best: \S+, [\d.]+ m \(mean final best of 3 runs\)\. Budget: 3 generations of 12 robots, 3 runs a treatment\. Claims: 3 of 4 checked/);
    // The page fits its width: no table or figure makes it scroll sideways.
    const widths = await tab.evaluate(() => [document.documentElement.scrollWidth, window.innerWidth]);
    assert.ok(widths[0] <= widths[1], `the page is ${widths[0]} px wide in a ${widths[1]} px window`);
    // Fig. 5 names the motors above its bars; Fig. 6's axis does not go below 0.
    const texts = await tab.$$eval('figure.chart', (figures) => Object.fromEntries(figures.map((f) => [
      f.dataset.figure, [...f.querySelectorAll('svg text')].map((t) => t.textContent.trim())])));
    assert.ok(texts['fig5-final-best'].includes('1 motor'), texts['fig5-final-best'].join('|'));
    assert.ok(!texts['fig6-best-over-evaluations'].some((t) => /^-\d/.test(t)),
              texts['fig6-best-over-evaluations'].join('|'));
    // The replay and the folding name their robot and its fitness.
    assert.match(await tab.$eval('#replay h2', (h) => h.textContent), /^Replay: \S+, run \d+: fitness -?[\d.]+ m$/);

    const rows = await tab.$$eval('#comparisons tr', (r) => r.length);
    assert.equal(rows, 1 + 3, 'one row per pair of treatments');
    const replay = await tab.evaluate(() => window.riboReplay);
    assert.equal(replay.error, null);
    assert.equal(replay.frames, 61, `replay has ${replay.frames} frames`);  // 300 steps, every 5th.
    assert.equal(replay.terrain, 'ROUGH');

    const view = await tab.$('#replay-view');
    await view.scrollIntoViewIfNeeded();
    // The page clipped to the view, not the element's own screenshot: that waits for the element
    // to hold still over two animation frames, which a playing replay rendered in software on a
    // loaded machine may not do within its timeout.
    const box = await view.boundingBox();
    assert.ok(box && box.width > 0 && box.height > 0, 'the 3D view has no size');
    const shot = await tab.screenshot({ clip: box, timeout: 120000 });
    if (screenshots) {
      fs.mkdirSync(screenshots, { recursive: true });
      fs.writeFileSync(path.join(screenshots, 'replay.png'), shot);
    }
    const colours = DistinctColours(shot);
    assert.ok(colours > 50, `the 3D view looks blank (${colours} colours)`);

    // The video draws the 3D view's scene: its first frame, rendered without a browser, is the
    // view at step 0 at the same size (a mean difference under 5 of 255; a wrong light gave 16),
    // and closer to it than the video's last frame is.
    await tab.click('#replay-play');
    await tab.evaluate(() => {
      const holder = document.getElementById('replay-view');
      holder.style.width = '640px';
      holder.style.height = '360px';
      window.dispatchEvent(new Event('resize'));
      const slider = document.getElementById('replay-step');
      slider.value = '0';
      slider.dispatchEvent(new Event('input'));
    });
    await tab.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
    const canvas = await (await tab.$('#replay-view canvas')).boundingBox();
    const still = DecodePng(await tab.screenshot({ clip: canvas, timeout: 120000 }));
    assert.deepEqual([still.width, still.height], [640, 360]);
    const best = JSON.parse(fs.readFileSync(path.join(out, 'report', 'report.json'), 'utf8'));
    const video = path.join(out, 'report', 'videos',
                            `${best.replay_treatment}-run-${String(best.replay_run ?? 0).padStart(2, '0')}.mp4`);
    const first = MeanDifference(still.rgb, VideoFrame(video, 640, 360, 0));
    const last = MeanDifference(still.rgb, VideoFrame(video, 640, 360, -1));
    console.log(`video against the 3D view at step 0: first frame ${first.toFixed(2)}, ` +
                `last ${last.toFixed(2)} (mean difference per channel)`);
    if (screenshots) {
      fs.writeFileSync(path.join(screenshots, 'replay-step0.png'), await tab.screenshot({ clip: canvas }));
      execFileSync('ffmpeg', ['-v', 'error', '-y', '-i', video, '-frames:v', '1',
                              path.join(screenshots, 'video-frame0.png')]);
    }
    assert.ok(first < 5, `the video's first frame is not the 3D view's (${first.toFixed(2)})`);
    // The walk is 3 s long, so the last pose is not far from the first: closer is enough.
    assert.ok(first < last, `the first frame (${first.toFixed(2)}) is no closer than the last (${last.toFixed(2)})`);
    assert.deepEqual(problems, []);

    if (screenshots) {
      await tab.setViewportSize({ width: 1200, height: 1500 });
      await tab.evaluate(() => window.scrollTo(0, 0));
      await tab.screenshot({ path: path.join(screenshots, 'report.png') });
    }
    console.log(`report page: ${charts.length} charts, ${images.length} images, ` +
                `${replay.frames} replay frames, 3D view with ${colours} colours; no errors`);
  } finally {
    await browser.close();
  }
} finally {
  fs.rmSync(work, { recursive: true, force: true });
}
