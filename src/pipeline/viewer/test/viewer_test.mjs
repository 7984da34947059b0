// Browser test of `medial_grasp view` (issue 11), run by ctest (src/pipeline/test/CMakeLists.txt):
// plans the salt can coarsely with --embed-geometry, writes the page, opens it from file:// in
// headless Debian Chromium (playwright-core, pinned in ../package-lock.json) with every non-file
// request refused, and checks it against the result file: no console errors, a canvas that is not
// blank (and whose blue/red pixels come from the grasp markers), the grasp counts, the
// force-closure and epsilon filters, stepping best first and clicking a grasp show its epsilon, the
// drawn hand touches the simulated contacts. Saves a screenshot for people to look at.
//
// usage: node viewer_test.mjs --cli PATH/medial_grasp --out-dir DIR [--chromium /usr/bin/chromium]
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

function arg(name, fallback) {
  const i = process.argv.indexOf(name);
  return i >= 0 && i + 1 < process.argv.length ? process.argv[i + 1] : fallback;
}
const cli = arg('--cli');
const outDir = path.resolve(arg('--out-dir', 'viewer_test_output'));
const chromiumPath = arg('--chromium', process.env.CHROMIUM || '/usr/bin/chromium');
if (!cli) throw new Error('usage: node viewer_test.mjs --cli PATH/medial_grasp --out-dir DIR');
fs.mkdirSync(outDir, { recursive: true });

const resultPath = path.join(outDir, 'salt_can.json');
const pagePath = path.join(outDir, 'salt_can.html');
const shotPath = path.join(outDir, 'salt_can_viewer.png');

test('viewer page for the salt can', { timeout: 240000 }, async (t) => {
  // A coarse, fast plan (rho = 2 cm), with the geometry the viewer draws and a robust top 3. Every
  // side grasp of the salt can closes; --no-end-face-limit keeps its top and bottom grasps, which
  // fail, so that the page has both kinds to draw and filter.
  execFileSync(cli, ['plan', 'salt_can', '--resolution', '0.02', '--embed-geometry', '--top', '3',
    '--robust-samples', '5', '--seed', '1', '--no-end-face-limit', '--quiet', '--out', resultPath],
  { stdio: 'inherit' });
  execFileSync(cli, ['view', resultPath, '--out', pagePath], { stdio: 'inherit' });
  const result = JSON.parse(fs.readFileSync(resultPath, 'utf8'));
  const total = result.grasps.length;
  const fcCount = result.grasps.filter((g) => g.force_closure).length;
  assert.ok(total > 0, 'the plan produced grasps');
  assert.ok(fcCount > 0 && fcCount < total, `both kinds of grasp present (${fcCount} of ${total} force closure)`);
  assert.equal(result.counts.force_closure, fcCount);
  assert.ok(result.geometry && result.geometry.hand && result.geometry.hand.links.length > 0, 'hand geometry embedded');

  const browser = await chromium.launch({
    executablePath: chromiumPath,
    args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist', '--disable-dev-shm-usage'],
  });
  t.after(() => browser.close());
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const errors = [];
  const external = [];
  await context.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file:')) return route.continue();
    external.push(url);
    return route.abort();
  });
  const page = await context.newPage();
  page.on('console', (m) => { if (m.type() === 'error') errors.push('console: ' + m.text()); });
  page.on('pageerror', (e) => errors.push('page error: ' + e.message));
  await page.goto(pathToFileURL(pagePath).href);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 120000 });
  const text = async (sel) => (await page.textContent(sel)).trim();
  const shown = async () => Number(await text('#shown-count'));
  // Draws the current frame and counts background, blue-ish and red-ish pixels of the canvas.
  const pixels = () => page.evaluate(() => {
    window.mgViewer.renderNow();
    const src = document.querySelector('#view canvas');
    const c = document.createElement('canvas');
    c.width = src.width;
    c.height = src.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(src, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    let background = 0, blue = 0, red = 0;
    for (let i = 0; i < d.length; i += 4) {
      const r = d[i], g = d[i + 1], b = d[i + 2];
      if (r > 245 && g > 245 && b > 245) background++;
      if (b > r + 60 && b > g + 40) blue++;
      if (r > g + 60 && r > b + 60) red++;
    }
    return { total: d.length / 4, background, blue, red };
  });
  const setLayers = async (on) => {
    for (const id of await page.$$eval('#layers input', (xs) => xs.filter((x) => !x.disabled).map((x) => x.id))) {
      await page.setChecked('#' + id, on.includes(id.replace('layer-', '')));
    }
  };

  await t.test('loads offline without console errors', () => {
    assert.deepEqual(errors, []);
    assert.deepEqual(external, []);
  });

  await t.test('canvas is not blank; blue and red pixels come from the grasp markers', async () => {
    const all = await pixels();
    assert.ok(all.total > 100000, `canvas size ${all.total}`);
    assert.ok(all.total - all.background > 0.02 * all.total, `drawn pixels ${all.total - all.background} of ${all.total}`);
    await setLayers(['markers']);
    const markers = await pixels();
    assert.ok(markers.blue > 20, `blue marker pixels ${markers.blue}`);
    assert.ok(markers.red > 20, `red marker pixels ${markers.red}`);
    await setLayers([]);
    const none = await pixels();
    assert.ok(none.blue + none.red < 0.1 * (markers.blue + markers.red), `with no layer ${none.blue} blue ${none.red} red`);
    await setLayers(['mesh', 'support', 'slices', 'rays', 'markers', 'selected']);
  });

  await t.test('grasp counts equal the result file', async () => {
    assert.equal(await shown(), total);
    assert.equal(Number(await text('#total-count')), total);
    assert.equal(Number(await text('#shown-fc-count')), fcCount);
  });

  await t.test('force-closure filter shows the force-closure grasps', async () => {
    await page.selectOption('#filter-fc', 'fc');
    assert.equal(await shown(), fcCount);
    await page.selectOption('#filter-fc', 'nonfc');
    assert.equal(await shown(), total - fcCount);
    await page.selectOption('#filter-fc', 'all');
    assert.equal(await shown(), total);
  });

  await t.test('epsilon threshold and heuristic filters', async () => {
    const eps = result.grasps.filter((g) => g.force_closure).map((g) => g.epsilon).sort((a, b) => a - b);
    const threshold = eps[Math.floor(eps.length / 2)];
    await page.fill('#filter-eps', String(threshold));
    assert.equal(await shown(), result.grasps.filter((g) => g.epsilon >= threshold).length);
    await page.fill('#filter-eps', '0');
    assert.equal(await shown(), total);
    const h = result.grasps[0].heuristic;
    await page.setChecked(`#heuristic-${h}`, false);
    assert.equal(await shown(), result.grasps.filter((g) => g.heuristic !== h).length);
    await page.setChecked(`#heuristic-${h}`, true);
    assert.equal(await shown(), total);
  });

  await t.test('stepping best first shows the best grasp and its epsilon', async () => {
    // Best first: the file's robust top ranking first.
    assert.ok(result.top.length > 0);
    await page.click('#step-next');
    const best = result.grasps[result.top[0]];
    const shownEps = Number(await page.getAttribute('#info-epsilon', 'data-value'));
    assert.equal(shownEps, best.epsilon);
    assert.ok(Math.abs(Number(await text('#info-epsilon')) - best.epsilon) <= 1e-5 * Math.max(best.epsilon, 1e-12));
    assert.equal(Number(await page.getAttribute('#info-grasp', 'data-id')), best.id);
    await page.click('#step-next');
    assert.equal(Number(await page.getAttribute('#info-epsilon', 'data-value')), result.grasps[result.top[1]].epsilon);
    await page.click('#step-prev');
    assert.equal(Number(await page.getAttribute('#info-epsilon', 'data-value')), best.epsilon);
  });

  await t.test('clicking a grasp marker shows its epsilon', async () => {
    await page.click('#step-clear');
    // The first grasp, best first, whose marker is on screen and in front at its centre.
    const target = await page.evaluate(() => {
      for (const i of window.mgViewer.bestOrder()) {
        const p = window.mgViewer.screenPositionOf(i);
        if (p.picks === i && p.x > 300 && p.x < window.innerWidth - 350 && p.y > 10 && p.y < window.innerHeight - 10) {
          return { index: i, x: p.x, y: p.y, ...window.mgViewer.grasps()[i] };
        }
      }
      return null;
    });
    assert.ok(target, 'a clickable grasp marker');
    await page.mouse.click(target.x, target.y);
    await page.waitForSelector('#info-epsilon');
    assert.equal(Number(await page.getAttribute('#info-epsilon', 'data-value')), result.grasps[target.id].epsilon);
    assert.equal(Number(await page.getAttribute('#info-grasp', 'data-id')), target.id);
  });

  await t.test('the drawn hand touches the simulated contacts', async () => {
    // Distance from each contact point to the link it names, with the hand placed by the page's
    // forward kinematics from the embedded URDF tree and the grasp's joint values.
    const gaps = await page.evaluate(() => window.mgViewer.bestOrder().flatMap((i) => window.mgViewer.contactGaps(i)));
    const finite = gaps.filter(Number.isFinite);
    assert.ok(finite.length > 0 && finite.length === gaps.length, `${finite.length} of ${gaps.length} gaps finite`);
    const worst = Math.max(...finite.map(Math.abs));
    assert.ok(worst < 0.005, `largest contact-to-link distance ${worst} m`);
  });

  await t.test('screenshot of the best grasp', async () => {
    await page.click('#step-clear');
    await page.click('#step-next');
    await page.click('#step-focus');
    await page.evaluate(() => window.mgViewer.renderNow());
    await page.screenshot({ path: shotPath });
    assert.ok(fs.statSync(shotPath).size > 10000);
    console.log(`viewer_test: screenshot ${shotPath}`);
  });

  await t.test('no console errors after the interaction', () => assert.deepEqual(errors, []));

  await t.test('two results, one without geometry: planner filter', async () => {
    // The same grasps as another planner's result without the optional geometry section.
    const other = { ...result, planner: 'grid' };
    delete other.geometry;
    const otherPath = path.join(outDir, 'salt_can_grid_copy.json');
    const bothPath = path.join(outDir, 'salt_can_two.html');
    fs.writeFileSync(otherPath, JSON.stringify(other));
    execFileSync(cli, ['view', otherPath, resultPath, '--out', bothPath, '--quiet'], { stdio: 'inherit' });
    const page2 = await context.newPage();
    page2.on('console', (m) => { if (m.type() === 'error') errors.push('console (two results): ' + m.text()); });
    page2.on('pageerror', (e) => errors.push('page error (two results): ' + e.message));
    await page2.goto(pathToFileURL(bothPath).href);
    await page2.waitForSelector('body[data-ready="true"]', { timeout: 120000 });
    const count = async () => Number((await page2.textContent('#shown-count')).trim());
    assert.equal(await count(), 2 * total);
    await page2.setChecked('#planner-grid', false);
    assert.equal(await count(), total);
    await page2.selectOption('#filter-fc', 'fc');
    assert.equal(await count(), fcCount);
    await page2.setChecked('#planner-grid', true);
    assert.equal(await count(), 2 * fcCount);
    await page2.close();
    assert.deepEqual(errors, []);
    assert.deepEqual(external, []);
  });
});
