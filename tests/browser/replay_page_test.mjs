// The replay page in headless Chromium with the network off (docs/replay.md):
//   node replay_page_test.mjs PAGE.html [--runs N] [--shots DIR]
// Checks: the page loads with no console error and requests nothing; the 3D view at the start,
// at the first push and at the fall differs where the moving things are and agrees elsewhere;
// the slider, a click on a panel and play move the robot; N views (2 on a diff page).
// --load-only stops after the load (its time printed, errors and requests checked).
// --shots DIR also writes screenshots of the page at those three moments.
import { pathToFileURL, fileURLToPath } from 'node:url';
import { resolve, join, dirname } from 'node:path';
import { createRequire } from 'node:module';

// playwright-core is installed in web/node_modules (scripts/setup.sh).
const webDir = process.env.GAITPROOF_WEB_DIR || join(dirname(fileURLToPath(import.meta.url)), '../../web');
const { chromium } = createRequire(join(webDir, 'package.json'))('playwright-core');

const args = process.argv.slice(2);
const pagePath = resolve(args[0]);
const runsExpected = args.includes('--runs') ? Number(args[args.indexOf('--runs') + 1]) : 1;
const loadOnly = args.includes('--load-only');  // measure the load, check only errors and requests
const shots = args.includes('--shots') ? args[args.indexOf('--shots') + 1] : null;
const url = pathToFileURL(pagePath).href;
let failures = 0, passes = 0;
const t0 = Date.now();
const stage = (what) => { if (process.env.GAITPROOF_TEST_STAGES) console.log(`${((Date.now() - t0) / 1000).toFixed(1)} s: ${what}`); };
function check(ok, what) {
  if (ok) ++passes; else { ++failures; console.log('FAILED: ' + what); }
}

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-dev-shm-usage'],
});
try {
  const context = await browser.newContext({ offline: true, viewport: { width: 1280, height: 900 } });
  const page = await context.newPage();
  const errors = [], requests = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => { if (r.url() !== url) requests.push(r.url()); });
  await page.route('**/*', (route) => (route.request().url() === url ? route.continue() : route.abort()));
  stage('launched');
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.gpReplay && window.gpReplay.ready, null, { timeout: 20000 });
  stage('loaded');
  console.log('page ready ' + (await page.evaluate(() => window.gpReplay.readyMs)).toFixed(0) + ' ms after navigation');
  check(errors.length === 0, 'no console error (got: ' + errors.join(' | ') + ')');
  check(requests.length === 0, 'no request (got: ' + requests.join(' ') + ')');
  if (loadOnly) {
    await browser.close();
    console.log(`${passes} passed, ${failures} failed`);
    process.exit(failures ? 1 : 0);
  }
  const views = await page.$$('.view canvas');
  check(views.length === runsExpected, `${runsExpected} 3D views (got ${views.length})`);

  // The moments to compare: the start, the first push (a few ticks in, the arrow drawn), the fall.
  const info = await page.evaluate(() => {
    // The earliest push and the earliest fall over the runs (a diff page's two plants reach them
    // at different times).
    const d = JSON.parse(document.getElementById('gp-data').textContent);
    const first = (kind) => {
      const t = d.runs.flatMap((r) => r.events.filter((e) => e.kind === kind).map((e) => e.t));
      return t.length ? Math.min(...t) : null;
    };
    return { dt: d.dt, n: window.gpReplay.n, push: first('push'), fall: first('fall') };
  });
  check(info.push !== null, 'the episode has a push');
  check(info.fall !== null, 'the episode falls');
  const kPush = Math.round(info.push / info.dt) + 3;
  const kFall = Math.min(info.n - 1, Math.round((info.fall ?? info.dt * (info.n - 1)) / info.dt));
  await page.evaluate(() => { document.getElementById('gp-follow').checked = false; });

  // Pixels of every 3D view at tick k (kept in the page), with the screen rectangles of what moves.
  const capture = (name, k) => page.evaluate(([nm, kk]) => {
    window.gpReplay.setTick(kk);
    window.__snaps = window.__snaps || {};
    window.__snaps[nm] = [...document.querySelectorAll('.view canvas')].map((c, i) => {
      const cv = document.createElement('canvas');
      cv.width = c.width; cv.height = c.height;
      const g = cv.getContext('2d');
      g.drawImage(c, 0, 0);
      return { w: c.width, h: c.height, px: g.getImageData(0, 0, c.width, c.height).data, rect: window.gpReplay.rects()[i] };
    });
  }, [name, k]);
  // Differing pixels of view v between two moments, inside the union of both moments' moving
  // rectangles (padded) and outside it.
  const compare = (an, bn, v) => page.evaluate(([an, bn, v]) => {
    const a = window.__snaps[an][v], b = window.__snaps[bn][v];
    const pad = 12;
    const x0 = Math.min(a.rect.x0, b.rect.x0) - pad, x1 = Math.max(a.rect.x1, b.rect.x1) + pad;
    const y0 = Math.min(a.rect.y0, b.rect.y0) - pad, y1 = Math.max(a.rect.y1, b.rect.y1) + pad;
    let inside = 0, outside = 0, outsideTotal = 0;
    for (let y = 0; y < a.h; ++y) for (let x = 0; x < a.w; ++x) {
      const i = 4 * (y * a.w + x);
      const d = Math.abs(a.px[i] - b.px[i]) + Math.abs(a.px[i + 1] - b.px[i + 1]) + Math.abs(a.px[i + 2] - b.px[i + 2]) > 24;
      const inRect = x >= x0 && x <= x1 && y >= y0 && y <= y1;
      if (inRect) inside += d; else { outside += d; ++outsideTotal; }
    }
    return { inside, outside, outsideTotal };
  }, [an, bn, v]);
  stage('before capture');
  await capture('start', 0);
  await capture('push', kPush);
  await capture('fall', kFall);
  for (let v = 0; v < views.length; ++v) {
    for (const [x, y] of [['start', 'push'], ['push', 'fall'], ['start', 'fall']]) {
      const c = await compare(x, y, v);
      check(c.inside > 200, `view ${v} ${x}/${y}: the robot's region differs (${c.inside} pixels)`);
      check(c.outside <= 0.002 * c.outsideTotal, `view ${v} ${x}/${y}: the rest agrees (${c.outside} of ${c.outsideTotal} pixels differ)`);
    }
  }
  stage('compared');
  if (shots) {
    for (const [name, k] of [['start', 0], ['push', kPush], ['fall', kFall]]) {
      await page.evaluate((kk) => window.gpReplay.setTick(kk), k);
      await page.screenshot({ path: join(shots, name + '.png'), fullPage: true });
    }
  }

  // The slider: a click at 60% of its width goes to about 60% of the episode and moves the robot.
  await page.evaluate(() => window.gpReplay.setTick(0));
  const before = await page.evaluate(() => window.gpReplay.bodies());
  const slider = await (await page.$('#gp-slider')).boundingBox();
  await page.mouse.click(slider.x + 0.6 * slider.width, slider.y + slider.height / 2);
  const kSlid = await page.evaluate(() => window.gpReplay.tick());
  check(Math.abs(kSlid - 0.6 * (info.n - 1)) < 0.05 * info.n, `the slider went to about 60% (tick ${kSlid} of ${info.n})`);
  const after = await page.evaluate(() => window.gpReplay.bodies());
  const moved = before.map((b, i) => Math.hypot(b[0] - after[i][0], b[1] - after[i][1], b[2] - after[i][2]));
  check(moved.every((m) => m > 1e-3), 'moving the slider moves the robot (' + moved.map((m) => m.toFixed(3)).join(', ') + ' m)');

  stage('slider');
  // A click in a panel moves the slider to its time.
  const over = await (await page.$('.panel .u-over')).boundingBox();
  await page.mouse.click(over.x + 0.25 * over.width, over.y + over.height / 2);
  const kPanel = await page.evaluate(() => window.gpReplay.tick());
  const sliderValue = await page.$eval('#gp-slider', (s) => Number(s.value));
  check(Math.abs(kPanel - 0.25 * (info.n - 1)) < 0.05 * info.n && sliderValue === kPanel,
    `a click in a panel at 25% moves the slider there (tick ${kPanel}, slider ${sliderValue})`);

  stage('panel');
  // Play advances the clock (at 0.25x too); pause stops it.
  await page.selectOption('#gp-speed', '0.25');
  await page.click('#gp-play');
  await page.waitForFunction((k0) => window.gpReplay.tick() > k0, kPanel, { timeout: 10000 });
  await page.click('#gp-play');
  check(await page.$eval('#gp-play', (b) => b.textContent === 'play'), 'pause stops playback');
  if (runsExpected > 1) {
    const diffMark = await page.$('.mark.difference');
    check(diffMark !== null, 'the first differing event is marked under the slider');
  }
  check(errors.length === 0, 'still no console error (got: ' + errors.join(' | ') + ')');
  check(requests.length === 0, 'still no request');
} finally {
  await browser.close();
}
console.log(`${passes} passed, ${failures} failed`);
process.exit(failures ? 1 : 0);
