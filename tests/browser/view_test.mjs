// The browser test of `mscale view` (ctest view.browser): headless Debian Chromium, software GL
// (SwiftShader), driven by playwright-core. It makes a small analysis, serves it, and in the page:
// moves a slider and checks that the canvas changed; picks a sphere by clicking and checks its
// pertinent scales against `mscale scales --roi`; saves and compares the file bitwise with
// `mscale edit` (header comments aside). Screenshots go to --out.
//   node view_test.mjs --mscale build/mscale --out out/browser [--points 20000] [--measure] [--h5 FILE.h5]
// --measure prints the load time, the slider-to-frame time (median of 15) and the server's time
// for a region of about 10k points instead of asserting; --h5 serves that analysis instead of
// making one (a plane-waves analysis, for the region's size).
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import readline from 'node:readline';

const args = process.argv.slice(2);
const opt = (name, dflt) => { const i = args.indexOf('--' + name); return i >= 0 ? args[i + 1] : dflt; };
const mscale = path.resolve(opt('mscale', 'build/mscale'));
const outDir = path.resolve(opt('out', 'out/browser'));
const points = Number(opt('points', '20000'));
const measure = args.includes('--measure');
const chromiumPath = opt('chromium', '/usr/bin/chromium');

let chromium;
try {
  ({ chromium } = await import('playwright-core'));
} catch (e) {
  console.log('view.browser: skipped, playwright-core is not installed (npm ci in tests/browser): ' + e.message);
  process.exit(77);
}
if (!fs.existsSync(chromiumPath)) {
  console.log('view.browser: skipped, no ' + chromiumPath + ' (Debian package chromium)');
  process.exit(77);
}

let failures = 0;
function check(ok, what, detail = '') {
  console.log((ok ? 'ok   ' : 'FAIL ') + what + (ok || !detail ? '' : ': ' + detail));
  if (!ok) failures++;
}
const run = (...a) => execFileSync(mscale, a, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });

/// The bytes of a PLY without its comment lines (they name the command that wrote it).
function withoutComments(file) {
  const b = fs.readFileSync(file);
  const end = b.indexOf('end_header\n');
  const header = b.subarray(0, end).toString('latin1').split('\n').filter((l) => !l.startsWith('comment')).join('\n');
  return Buffer.concat([Buffer.from(header, 'latin1'), b.subarray(end)]);
}

fs.mkdirSync(outDir, { recursive: true });
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'mscale-browser-'));
const h5 = opt('h5') ? path.resolve(opt('h5')) : path.join(work, 'waves.h5');
let t0 = Date.now();
if (!opt('h5')) {
  run('synth', 'plane-waves', '-n', String(points), '-o', path.join(work, 'waves.ply'), '--quiet');
  run('analyze', path.join(work, 'waves.ply'), '-o', h5, '--scales', '8', '--quiet');
  console.log(`analysis of ${points} points in ${((Date.now() - t0) / 1000).toFixed(1)} s`);
}

const saved = path.join(work, 'view.ply');
const server = spawn(mscale, ['view', h5, '--port', '0', '-o', saved], { stdio: ['ignore', 'pipe', 'inherit'] });
const url = await new Promise((resolve, reject) => {
  const rl = readline.createInterface({ input: server.stdout });
  rl.once('line', (line) => {
    const m = /^URL: (http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]{32})$/.exec(line);
    m ? resolve(m[1]) : reject(new Error('first line is not the URL: ' + line));
  });
  server.once('exit', (code) => reject(new Error('mscale view exited with ' + code)));
});

const browser = await chromium.launch({
  executablePath: chromiumPath,
  args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--ignore-gpu-blocklist'],
});
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on('console', (m) => m.type() === 'error' && console.log('page: ' + m.text()));
  t0 = Date.now();
  await page.goto(url);
  await page.waitForFunction(() => window.mscaleView && (window.mscaleView.ready || window.mscaleView.error), null, { timeout: 120000 });
  const loaded = await page.evaluate(() => ({ error: window.mscaleView.error, load: window.mscaleView.loadSeconds, timings: window.mscaleView.timings }));
  const navigationSeconds = (Date.now() - t0) / 1000;
  check(!loaded.error, 'the page loads and draws', loaded.error);
  if (loaded.error) throw new Error(loaded.error);
  await page.screenshot({ path: path.join(outDir, 'view-loaded.png') });

  // The canvas's pixels, read through a 2D canvas: what the user sees.
  const pixels = () => page.evaluate(() => {
    const c = document.getElementById('gl'), d = document.createElement('canvas');
    d.width = c.width; d.height = c.height;
    const x = d.getContext('2d');
    x.drawImage(c, 0, 0);
    return Array.from(x.getImageData(0, 0, d.width, d.height).data);
  });
  const frames = () => page.evaluate(() => window.mscaleView.frames);
  async function moveSlider(band, value) {
    const before = await frames();
    await page.locator(`#sliders input[type=range][data-band="${band}"]`).fill(String(value));
    await page.waitForFunction((n) => window.mscaleView.frames > n, before);
    return page.evaluate(() => window.mscaleView.lastFrameMs);
  }

  if (measure) {
    const times = [];
    // Gains on the sliders' 0.01 grid and exact in binary: the input keeps them as given.
    const values = [0.5, 1.5, 2.5, 0.25, 2, 3, 0, 1.25, 0.75, 2.25, 1.75, 2.75, 1, 0.5, 2.5];
    for (const v of values) times.push(await moveSlider(0, v));
    times.sort((a, b) => a - b);
    // A sphere holding about 10k points of the unit square's million: r = sqrt(0.01 / pi).
    const meta = await page.evaluate(() => fetch('/api/meta' + location.search).then((r) => r.json()));
    const c = meta.centre, n = meta.points, r = Math.sqrt((10000 / n) / Math.PI);
    const regionMs = [];
    let regionPoints = 0;
    for (let k = 0; k < 5; ++k) {
      const spec = `sphere:${c[0] + 0.01 * k},${c[1]},${c[2]},${r}`;
      // Timed in the page, as the page waits: playwright's round trip to the browser is not the user's.
      const { ms, j } = await page.evaluate(async (body) => {
        const t = performance.now();
        const j = await fetch('/api/region' + location.search, { method: 'POST', body }).then((x) => x.json());
        return { ms: performance.now() - t, j };
      }, spec);
      regionMs.push(ms);
      regionPoints = j.scales.region_points;
    }
    regionMs.sort((a, b) => a - b);
    console.log(`MEASURE region of ${regionPoints} points: scales in ${regionMs[2].toFixed(1)} ms (median of 5, request to JSON in the page)`);
    // The same pick through the page: scales, the band sums of every shown point, new sliders.
    const pickMs = await page.evaluate(async ([x, y, z, rr]) => {
      const t = performance.now();
      await window.mscaleView.pickSphere(x, y, z, rr);
      return performance.now() - t;
    }, [c[0], c[1], c[2], r]);
    console.log(`MEASURE region pick in the page (scales, band sums of ${n} points, sliders): ${pickMs.toFixed(0)} ms`);
    console.log(`MEASURE points=${points} load_page_s=${loaded.load.toFixed(2)} navigation_to_ready_s=${navigationSeconds.toFixed(2)} ` +
                `slider_to_frame_ms_median=${times[7].toFixed(1)} min=${times[0].toFixed(1)} max=${times[14].toFixed(1)}`);
    console.log('MEASURE load steps (ms from start, cumulative): ' + JSON.stringify(loaded.timings));
    await page.screenshot({ path: path.join(outDir, `view-${points}.png`) });
  } else {
    // 1. A slider move changes the picture (uniforms only: no request is made for it).
    const before = await pixels();
    let requests = 0;
    page.on('request', () => requests++);
    await moveSlider(0, 3);
    const after = await pixels();
    let changed = 0;
    for (let i = 0; i < before.length; i += 4) if (before[i] !== after[i] || before[i + 1] !== after[i + 1] || before[i + 2] !== after[i + 2]) changed++;
    check(changed > 100, `a slider move changes the canvas (${changed} pixels)`);
    check(requests === 0, `a slider move makes no request (${requests})`);
    await page.screenshot({ path: path.join(outDir, 'view-slider.png') });
    await moveSlider(0, 1);

    // 2. Click the middle of the canvas: a sphere, and its scales are those of `mscale scales --roi`.
    const box = await page.locator('#gl').boundingBox();
    const lastId = await page.evaluate(() => (window.mscaleView.lastRegion || {}).id);
    await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
    await page.waitForFunction((id) => window.mscaleView.lastRegion && window.mscaleView.lastRegion.id !== id, lastId, { timeout: 60000 });
    const region = await page.evaluate(() => window.mscaleView.lastRegion);
    check(/^sphere:/.test(region.roi), 'a click picks a sphere: ' + region.roi);
    const json = path.join(work, 'scales.json');
    run('scales', h5, '--roi', region.roi, '--json', json, '--quiet');
    const cli = JSON.parse(fs.readFileSync(json, 'utf8'));
    check(JSON.stringify(cli.bands) === JSON.stringify(region.scales.bands), 'the region\'s bands are those of mscale scales --roi',
          JSON.stringify(cli.bands) + ' vs ' + JSON.stringify(region.scales.bands));
    check(JSON.stringify(cli) === JSON.stringify(region.scales), 'the whole scales report is that of mscale scales --json');
    await page.waitForFunction(() => document.getElementById('figure').complete && document.getElementById('figure').naturalWidth > 0);
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const picked = await pixels();
    check(await page.evaluate(() => document.querySelectorAll('#sliders input[type=range]').length) === cli.bands.length,
          'one slider per band');

    // 3. A local edit, saved, is bitwise `mscale edit` with the same ROI, gains and falloff.
    const B = cli.bands.length;
    const gains = Array.from({ length: B }, (_, b) => (b === B - 1 ? 2.5 : b === 0 ? 1 : 0.5));
    for (let b = 0; b < B; ++b) if (gains[b] !== 1) await moveSlider(b, gains[b]);
    await page.screenshot({ path: path.join(outDir, 'view-region.png') });
    await page.click('#save');
    await page.waitForFunction(() => window.mscaleView.lastSave, null, { timeout: 120000 });
    const falloff = await page.evaluate(() => window.mscaleView.lastSaveRequest.edits[0].falloff);
    const sent = await page.evaluate(() => window.mscaleView.lastSaveRequest.edits[0].gains);
    check(JSON.stringify(sent) === JSON.stringify(gains), 'the page sends the slider gains', JSON.stringify(sent));
    const edited = path.join(work, 'edit.ply');
    run('edit', h5, '--roi', region.roi, '--gains', gains.map(String).join(','), '--falloff', String(falloff), '-o', edited, '--quiet');
    check(fs.existsSync(saved) && withoutComments(saved).equals(withoutComments(edited)),
          'the saved PLY is bitwise mscale edit\'s (header comments aside)');

    // 4. Apply keeps the edit with the gains back at 1; Undo gives the picture of the picked
    // region unedited; Reset the first picture.
    await page.click('#commit');
    await page.waitForFunction(() => document.getElementById('edits').textContent.startsWith('1 edit'));
    const applied = await pixels();
    check(applied.some((v, i) => v !== picked[i]), 'an applied edit stays drawn with the sliders back at 1');
    check(await page.evaluate(() => [...document.querySelectorAll('#sliders input[type=range]')].every((e) => e.value === '1')),
          'the sliders are back at 1 after Apply');
    let f = await frames();
    await page.click('#undo');
    await page.waitForFunction((n) => window.mscaleView.frames > n, f);
    const undone = await pixels();
    const undoDiff = undone.filter((v, i) => v !== picked[i]).length;
    check(undoDiff === 0, `undo gives the unedited picture of the region back (${undoDiff} values differ)`);

    // 5. Shift-drag a rectangle: a box of the points inside, with the scales of mscale scales --roi.
    const idBefore = await page.evaluate(() => window.mscaleView.lastRegion.id);
    await page.keyboard.down('Shift');
    await page.mouse.move(box.x + box.width * 0.3, box.y + box.height * 0.4);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width * 0.45, box.y + box.height * 0.55, { steps: 5 });
    await page.mouse.up();
    await page.keyboard.up('Shift');
    await page.waitForFunction((id) => window.mscaleView.lastRegion.id !== id, idBefore, { timeout: 60000 });
    const boxRegion = await page.evaluate(() => window.mscaleView.lastRegion);
    check(/^box:/.test(boxRegion.roi), 'a shift-drag picks a box: ' + boxRegion.roi);
    run('scales', h5, '--roi', boxRegion.roi, '--json', json, '--quiet');
    check(JSON.stringify(JSON.parse(fs.readFileSync(json, 'utf8'))) === JSON.stringify(boxRegion.scales),
          'the box\'s scales are those of mscale scales --roi');
    check(boxRegion.scales.region_points > 0 && boxRegion.scales.region_points < points, `the box holds ${boxRegion.scales.region_points} points`);
    await page.screenshot({ path: path.join(outDir, 'view-box.png') });
    await page.click('#reset');
    await page.waitForFunction((id) => window.mscaleView.lastRegion.id !== id, boxRegion.id);
    const resetPixels = await pixels();
    const diff = resetPixels.filter((v, i) => v !== before[i]).length;
    check(diff === 0, `reset gives the first picture back (${diff} values differ)`);
  }
} finally {
  await browser.close();
  server.kill('SIGINT');
  await new Promise((r) => server.once('exit', r));
  fs.rmSync(work, { recursive: true, force: true });
}
console.log(failures ? `view.browser: ${failures} check(s) failed` : 'view.browser: all checks passed; screenshots in ' + outDir);
process.exit(failures ? 1 : 0);
