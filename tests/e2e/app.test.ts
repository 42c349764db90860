// The app in chromium on WASM: generating from a link, the panel's density and curliness, the side
// by side view, files out (read by TypeScript and by Python) and in (malformed ones refused), share
// links. One browser and one page for the file, in order: each test starts from the hairstyle the
// one before left on screen and says what it needs of it.
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, inject, test } from 'vitest';
import { recipeToJson, type Recipe } from '../../web/src/hair/recipe';
import { strandCount } from '../../web/src/io/hairstyle';
import {
  decodePng, download, launchBrowser, luminance, meanDifference, newPage, nextFrames, pageStatus, waitForHairstyle,
} from './harness.mjs';
import {
  expectDrawn, keep, link, MAX_BACKGROUND, maxDifference, middle, MIN_VARIANCE, parse, screenshot,
} from './support';

const origin = inject('origin');
const PYTHON = '.venv/bin/python';
const FIRST = { seed: 3, strands: 1500, guides: 256 };
// The most curled of the first 44 prior samples (docs/model-card.md, "Curls"): wavy, not curly;
// N(0, I) draws of the guide latent seldom give a curly hairstyle (issue 14's style prior).
const CURLY = { seed: 0, strands: 2000, guides: 512, style: 'curly' };

let browser: Browser;
let page: Page;
const log: string[] = [];
/** The camera as the page first showed it (window.__tress.camera), before any test moved it. */
let startCamera: Camera;

beforeAll(async () => {
  browser = await launchBrowser();
  page = await newPage(browser, (line) => log.push(line));
  await page.goto(origin + link(FIRST));
  await waitForHairstyle(page, { strands: FIRST.strands });
  startCamera = await camera();
});

afterAll(async () => {
  await browser?.close();
});

/** The strand count in the density slider's label ("strands 1,500"). */
/** How far the points of two saves of the same strands are apart: roots that moved, the mean and
 * largest distance of the other points, and the share of them that moved by more than 1e-6 m. */
function displacement(a: ReturnType<typeof parse>, b: ReturnType<typeof parse>) {
  expect(b.offsets).toEqual(a.offsets);
  let roots = 0;
  let sum = 0;
  let count = 0;
  let moved = 0;
  let largest = 0;
  for (let s = 0; s + 1 < a.offsets.length; s++) {
    for (let p = a.offsets[s]; p < a.offsets[s + 1]; p++) {
      const d = Math.hypot(a.points[3 * p] - b.points[3 * p], a.points[3 * p + 1] - b.points[3 * p + 1],
        a.points[3 * p + 2] - b.points[3 * p + 2]);
      if (p === a.offsets[s]) {
        if (d !== 0) roots++;
      } else {
        sum += d;
        count++;
        if (d > 1e-6) moved++;
        largest = Math.max(largest, d);
      }
    }
  }
  return { roots, mean: sum / count, largest, moved: moved / count };
}

async function densityLabel(): Promise<number> {
  const text = await page.locator('.lil-controller.log-slider .lil-name').textContent();
  const match = /^strands ([\d,]+)$/.exec(text ?? '');
  if (match === null) throw new Error(`The density slider's label reads ${JSON.stringify(text)}`);
  return Number(match[1].replaceAll(',', ''));
}

/** The panel's controller named `name` (exactly). */
function controller(name: string) {
  return page.locator('.lil-controller').filter({ has: page.locator('.lil-name', { hasText: new RegExp(`^${name}$`) }) });
}

/** Clicks a lil-gui slider at `fraction` of its width (lil-gui maps x linearly onto min..max). */
async function clickSlider(slider: ReturnType<Page['locator']>, fraction: number): Promise<void> {
  const box = await slider.boundingBox();
  if (box === null) throw new Error('The slider is not visible');
  await slider.click({ position: { x: fraction * box.width, y: box.height / 2 } });
}

/**
 * Asserts that `mine`, the page's strands of `recipe`, are `tress generate --recipe`'s: roots
 * exactly (the sampler and the UV table are bit-exact); curves within the graphs' float32
 * differences (onnxruntime-web's WASM kernels against native ones) for the strands keep-out leaves
 * alone (at least 80 % of a hairstyle's), and within 2 cm for those it re-places, whose walk along
 * the skin magnifies them (9.5 mm measured on an AMD EPYC; native kernels differ by CPU)
 * (docs/generation.md, "What a recipe reproduces").
 */
function expectLikePython(recipe: Recipe, mine: ReturnType<typeof parse>, name: string): void {
  if (!existsSync(PYTHON)) throw new Error(`${PYTHON} is missing: \`make venv\` (make test-e2e does it) makes it`);
  const file = keep(`${name}-page.recipe.json`, new TextEncoder().encode(JSON.stringify(recipeToJson(recipe))));
  const theirs = keep(`${name}-python.hair`, new Uint8Array());
  execFileSync('.venv/bin/tress', ['generate', '--recipe', file, '--out', theirs], { encoding: 'utf8' });
  const python = parse('python.hair', new Uint8Array(readFileSync(theirs)));
  expect(python.offsets).toEqual(mine.offsets);
  const differences: number[] = [];
  for (let s = 0; s + 1 < mine.offsets.length; s++) {
    const root = 3 * mine.offsets[s];
    expect([...mine.points.subarray(root, root + 3)], `root of strand ${s}`).toEqual([...python.points.subarray(root, root + 3)]);
    let max = 0;
    for (let q = root; q < 3 * mine.offsets[s + 1]; q++) max = Math.max(max, Math.abs(mine.points[q] - python.points[q]));
    differences.push(max);
  }
  differences.sort((a, b) => a - b);
  console.log(`${name}: page against tress, 80th percentile strand ${differences[Math.floor(0.8 * differences.length)].toExponential(2)} m, `
    + `90th ${differences[Math.floor(0.9 * differences.length)].toExponential(2)} m, worst ${differences[differences.length - 1].toExponential(2)} m`);
  expect(differences[Math.floor(0.8 * differences.length)], '80th percentile strand').toBeLessThanOrEqual(1e-5);
  expect(differences[differences.length - 1], 'worst strand').toBeLessThanOrEqual(2e-2);
}

async function saveHair(name?: string) {
  const file = await download(page, 'save .hair');
  if (name !== undefined) keep(name, file.bytes);
  return file;
}

describe('the app on WASM', () => {
  test('loads and generates from a link', async () => {
    const status = await pageStatus(page);
    expect(status.state).toBe('ready');
    expect(status.backend).toBe('wasm');
    expect(status.error).toBeNull();
    expect(status.isolated).toBe(true);
    expect(status.strands).toBe(FIRST.strands);
    expect(status.points).toBe(FIRST.strands * 100);
    expect(status.recipe).toMatchObject(FIRST);
    expect(status.stats).toMatch(/^1,500 strands · 150,000 points · WASM, \d+ threads?( \+ \d+ strand lanes)? · /);
    // The page rewrites the link with the model it used.
    expect(status.hash).toMatch(/&model=[0-9a-f]{16}$/);
    expect(await densityLabel()).toBe(FIRST.strands);
    const { image, view } = await screenshot(page, 'wasm-ready');
    expectDrawn(image, view, 'the first hairstyle');
    expect(log.filter((line) => line.startsWith('[page error]') && !line.includes('onnxruntime'))).toEqual([]);
  });

  test('the strand count is the density slider\'s, on the page and in a saved file', async () => {
    // log10 slider 1,000..100,000: a fifth of the way is 10^3.4, shown as 2,500.
    await clickSlider(page.locator('.lil-controller.log-slider .lil-slider'), 0.2);
    const strands = await densityLabel();
    expect(strands).not.toBe(FIRST.strands);
    expect(strands).toBeGreaterThan(1000);
    expect(strands).toBeLessThan(4000);
    const status = await waitForHairstyle(page, { strands });
    expect(status.recipe?.strands).toBe(strands);
    expect(status.points).toBe(strands * 100);
    expect(status.stats).toContain(`${strands.toLocaleString('en-US')} strands`);
    expect(status.hash).toContain(`strands=${strands}&`);
    const file = await saveHair();
    expect(strandCount(parse(file.name, file.bytes))).toBe(strands);
    const ply = await download(page, 'save .ply');
    expect(strandCount(parse(ply.name, ply.bytes))).toBe(strands);
  });

  test('changing curliness moves the points but not the roots', async () => {
    const before = await pageStatus(page);
    const curliness = controller('curliness');
    const beforeFile = await saveHair('curliness-before.hair');
    // curliness 0..2: a quarter of the way is 0.5 (the link had 1).
    await clickSlider(curliness.locator('.lil-slider'), 0.25);
    const value = Number(await curliness.locator('input').inputValue());
    expect(value).not.toBe(before.recipe?.curliness);
    await waitForHairstyle(page, { strands: before.strands, recipe: { ...before.recipe, curliness: value } });
    const afterFile = await saveHair('curliness-after.hair');
    const moved = displacement(parse(beforeFile.name, beforeFile.bytes), parse(afterFile.name, afterFile.bytes));
    expect(moved.roots).toBe(0);
    // Curls shape every strand; a point near the root may move by almost nothing.
    expect(moved.moved).toBeGreaterThan(0.9);
    expect(moved.largest).toBeGreaterThan(1e-5);
  });

  test('side by side shows two viewports, the dense strands and the guides', async () => {
    await controller('show').locator('select').selectOption('side by side');
    // Either way round (viewModes.ts decides).
    await expect.poll(async () => (await page.locator('.view-labels > div').allTextContents()).sort())
      .toEqual(['dense strands', 'guides']);
    await nextFrames(page);
    const { image, view } = await screenshot(page, 'side-by-side');
    const half = Math.floor(view.width / 2);
    const left = { x: view.x, y: view.y, width: half, height: view.height };
    const right = { ...left, x: view.x + half };
    expectDrawn(image, left, 'the left view');
    expectDrawn(image, right, 'the right view');
    // The same head in both halves, different hair: dense strands against a few hundred guides.
    const difference = meanDifference(image, middle(left), middle(right));
    expect(difference, `mean difference of the halves ${difference.toFixed(2)}`).toBeGreaterThan(2);
    await controller('show').locator('select').selectOption('dense');
    await expect.poll(() => page.locator('.view-labels > div').count()).toBe(1);
    await nextFrames(page);
    const single = await screenshot(page, 'dense');
    expectDrawn(single.image, single.view, 'the single view');
    expect((await pageStatus(page)).state).toBe('ready');
  });

  test('a saved .hair reads in Python with the same strands and points', async () => {
    if (!existsSync(PYTHON)) throw new Error(`${PYTHON} is missing: \`make venv\` (make test-e2e does it) makes it`);
    const status = await pageStatus(page);
    const file = await saveHair('python.hair');
    const path = keep(file.name, file.bytes);
    const script = 'import json, sys; from tress import formats; h = formats.read(sys.argv[1]); '
      + 'print(json.dumps({"strands": h.n_strands, "points": h.n_points, "root": h.points[0].tolist(), '
      + '"tip": h.points[-1].tolist()}))';
    const out = JSON.parse(execFileSync(PYTHON, ['-c', script, path], { encoding: 'utf8' })) as {
      strands: number; points: number; root: number[]; tip: number[];
    };
    expect(out.strands).toBe(status.strands);
    expect(out.points).toBe(status.points);
    const h = parse(file.name, file.bytes);
    // Both readers give the file's float32 values.
    expect(out.root).toEqual([...h.points.subarray(0, 3)]);
    expect(out.tip).toEqual([...h.points.subarray(h.points.length - 3)]);
  });

  test('a saved .usda holds the guides apart and opens in usd-core as a valid groom', async () => {
    if (!existsSync(PYTHON)) throw new Error(`${PYTHON} is missing: \`make venv\` (make test-e2e does it) makes it`);
    const status = await pageStatus(page);
    const file = await download(page, 'save .usda');
    const path = keep(file.name, file.bytes);
    const script = 'import json, sys; from pxr import Usd, UsdValidation; from tress import formats; '
      + 'h = formats.read(sys.argv[1]); s = Usd.Stage.Open(sys.argv[1]); '
      + 'v = UsdValidation.ValidationContext(UsdValidation.ValidationRegistry().GetOrLoadAllValidators()); '
      + 'print(json.dumps({"strands": h.n_strands, "guides": int(h.guide.sum()), "errors": len(v.Validate(s)), '
      + '"prims": [c.GetName() for c in s.GetDefaultPrim().GetChildren()]}))';
    const out = JSON.parse(execFileSync(PYTHON, ['-c', script, path], { encoding: 'utf8' })) as {
      strands: number; guides: number; errors: number; prims: string[];
    };
    const guides = (status.recipe as Recipe).guides;
    expect(out).toEqual({ strands: status.strands + guides, guides, errors: 0, prims: ['Strands', 'Guides'] });

    // Its closest guides are the model's blend, as `tress generate --recipe` writes them: the same
    // triplets (a near tie may flip between WASM's and native kernels' weights) within 1e-4, and
    // not the uv rule a file's hair gets (docs/interop.md "Which closest guides a file gets").
    const recipe = keep('usda-page.recipe.json', new TextEncoder().encode(JSON.stringify(recipeToJson(status.recipe as Recipe))));
    const theirs = keep('usda-python.usda', new Uint8Array());
    execFileSync('.venv/bin/tress', ['generate', '--recipe', recipe, '--out', theirs], { encoding: 'utf8' });
    const compare = 'import json, sys; import numpy as np; from pxr import Usd; from tress import formats; '
      + 'from tress.core.closest_guides import closest_guides; '
      + 'strands = lambda s: s.GetPrimAtPath("/Groom/Strands"); '
      + 'get = lambda f, n: (lambda s: np.array(strands(s).GetAttribute("primvars:" + n).Get()))(Usd.Stage.Open(f)); '
      + 'mine, theirs = (get(f, "groom_closest_guides") for f in sys.argv[1:]); '
      + 'w, v = (get(f, "groom_guide_weights") for f in sys.argv[1:]); same = (mine == theirs).all(1); '
      + 'rule = closest_guides(formats.read(sys.argv[1])); '
      + 'print(json.dumps({"same": float(same.mean()), "weights": float(np.abs(w - v)[same].max()), '
      + '"sums": float(np.abs(w.sum(1) - 1).max()), "rule": float(np.abs(w - rule.weights).max())}))';
    const closest = JSON.parse(execFileSync(PYTHON, ['-c', compare, path, theirs], { encoding: 'utf8' })) as {
      same: number; weights: number; sums: number; rule: number;
    };
    log.push(`closest guides, page against Python: ${JSON.stringify(closest)}`);
    expect(closest.same).toBeGreaterThanOrEqual(0.99);
    expect(closest.weights).toBeLessThanOrEqual(1e-4);
    expect(closest.sums).toBeLessThanOrEqual(1e-6);
    expect(closest.rule).toBeGreaterThan(0.1);
  });

  test("the page's recipe equals `tress generate --recipe` within docs/generation.md's bound", async () => {
    if (!existsSync(PYTHON)) throw new Error(`${PYTHON} is missing: \`make venv\` (make test-e2e does it) makes it`);
    const status = await pageStatus(page);
    expectLikePython(status.recipe as Recipe, parse('page.hair', (await saveHair('recipe-page.hair')).bytes), 'recipe');
  });

  test('a share link opened in a new page draws identical positions', async () => {
    const context = page.context();
    await context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin });
    await page.locator('.lil-controller.lil-function button', { hasText: 'copy share link' }).click();
    const shared = await page.evaluate(() => navigator.clipboard.readText());
    expect(shared).toBe(page.url());
    const here = await pageStatus(page);
    const mine = await saveHair('share-here.hair');

    const other = await newPage(browser, (line) => log.push(`[share] ${line}`));
    try {
      await other.goto(shared);
      const there = await waitForHairstyle(other, { recipe: here.recipe });
      expect(there.strands).toBe(here.strands);
      const theirs = await download(other, 'save .hair');
      keep('share-there.hair', theirs.bytes);
      expect(theirs.bytes.equals(mine.bytes)).toBe(true);
      const { image, view } = await screenshot(other, 'share-link');
      expectDrawn(image, view, 'the shared hairstyle');
    } finally {
      await other.close();
    }
  });

  test('a malformed file shows an error and leaves the hairstyle as it was', async () => {
    const before = await pageStatus(page);
    const good = await saveHair();
    const truncated = good.bytes.subarray(0, Math.floor(good.bytes.length / 2));
    // Deterministic noise after a plausible start.
    const garbage = Buffer.alloc(4096);
    for (let i = 0, x = 12345; i < garbage.length; i++) {
      x = (x * 1103515245 + 12345) >>> 0;
      garbage[i] = x >>> 24;
    }
    Buffer.from('ply\nformat binary_little_endian 1.0\n').copy(garbage);
    for (const [name, bytes] of [['truncated.hair', truncated], ['garbage.ply', garbage]] as const) {
      await page.setInputFiles('input[type=file]', { name, mimeType: 'application/octet-stream', buffer: Buffer.from(bytes) });
      await expect.poll(async () => (await pageStatus(page)).error, { timeout: 30_000 }).not.toBeNull();
      const after = await pageStatus(page);
      expect(after.error).toContain(name);
      expect(after.state).toBe('ready');
      expect(after.strands).toBe(before.strands);
      expect(after.recipe).toEqual(before.recipe);
      expect(after.hash).toBe(before.hash);
      const { image, view } = await screenshot(page, `malformed-${name.replace('.', '-')}`);
      expectDrawn(image, view, `the hairstyle after ${name}`);
      const still = await saveHair();
      expect(still.bytes.equals(good.bytes)).toBe(true);
      await page.locator('#error button').click();
      expect((await pageStatus(page)).error).toBeNull();
    }
  });

  test('a saved .hair opens again as the same hairstyle', async () => {
    const before = await pageStatus(page);
    const saved = await saveHair();
    await page.setInputFiles('input[type=file]', { name: 'again.hair', mimeType: 'application/octet-stream', buffer: saved.bytes });
    const opened = await waitForHairstyle(page, { recipe: null, strands: before.strands });
    expect(opened.error).toBeNull();
    expect(opened.stats).toMatch(/^again(\.hair)? \(opened/);
    // The link described the generated hairstyle, so the page drops it.
    expect(opened.hash).toBe('');
    const { image, view } = await screenshot(page, 'opened-hair');
    expectDrawn(image, view, 'the opened hairstyle');
    const resaved = await download(page, 'save .hair');
    expect(resaved.name).toBe('again.hair');
    // Not the same bytes: a read .hair has a width per strand (the default thickness), which the
    // writer then stores. The same strands and points: its roots are on the scalp already, so the
    // page does not fit it.
    expect(maxDifference(parse(saved.name, saved.bytes), parse(resaved.name, resaved.bytes))).toBe(0);
  });
});

describe('curls on WASM', () => {
  test(`on a curly recipe (style curly, seed ${CURLY.seed}) curliness 0 -> 1 moves the hair by millimetres, and re-rolling curls moves them`, async () => {
    await page.goto(origin + link({ ...CURLY, curliness: 0 }));
    await waitForHairstyle(page, { strands: CURLY.strands, recipe: { ...CURLY, curliness: 0 } });
    const flat = parse('curly-0.hair', (await saveHair('curly-0.hair')).bytes);
    await clickSlider(controller('curliness').locator('.lil-slider'), 0.5); // 0..2: the middle is 1
    const curliness = Number(await controller('curliness').locator('input').inputValue());
    expect(curliness).toBeCloseTo(1, 1);
    await waitForHairstyle(page, { strands: CURLY.strands, recipe: { ...CURLY, curliness } });
    const curly = parse('curly-1.hair', (await saveHair('curly-1.hair')).bytes);
    const { image, view } = await screenshot(page, 'curly-1');
    expectDrawn(image, view, 'the curly hairstyle');
    const before = await pageStatus(page);
    await page.locator('.lil-controller.lil-function button', { hasText: 're-roll curls' }).click();
    await expect.poll(async () => (await pageStatus(page)).recipe?.curl_seed).not.toBe(before.recipe?.curl_seed);
    await waitForHairstyle(page, { strands: CURLY.strands, recipe: { curliness } });
    const rerolled = parse('curly-rerolled.hair', (await saveHair('curly-rerolled.hair')).bytes);
    const curled = displacement(flat, curly);
    const moved = displacement(curly, rerolled);
    console.log(`curliness 0 -> 1: mean ${(curled.mean * 1e3).toFixed(2)} mm; re-roll: mean ${(moved.mean * 1e3).toFixed(2)} mm`);
    expect(curled.roots + moved.roots, 'roots moved').toBe(0);
    // Measured in Python on this recipe: 7.0 mm and 9.3 mm; issue 13 asks 2 mm of curliness on a
    // curly recipe.
    expect(curled.mean, 'curliness 0 -> 1, mean point move (m)').toBeGreaterThanOrEqual(2e-3);
    expect(moved.mean, 're-roll curls, mean point move (m)').toBeGreaterThanOrEqual(2e-3);
  });
});

describe('style priors on WASM', () => {
  const STYLED = { ...FIRST, seed: 8, style: 'curly' };

  test('a page without a link draws style "any", and the selector offers every style of the models', async () => {
    const fresh = await newPage(browser, (line) => log.push(`[fresh] ${line}`));
    try {
      await fresh.goto(`${origin}/?backend=wasm`);
      const status = await waitForHairstyle(fresh, { recipe: { style: 'any' } });
      expect(status.hash).toMatch(/&style=any&model=[0-9a-f]{16}$/);
      const select = fresh.locator('.lil-controller').filter({ has: fresh.locator('.lil-name', { hasText: /^style$/ }) }).locator('select');
      expect(await select.inputValue()).toBe('any');
      const options = await select.locator('option').allTextContents();
      expect(options[0]).toBe('any');
      expect(options).toContain('curly');
      expect(options[options.length - 1]).toMatch(/^prior/);
    } finally {
      await fresh.close();
    }
  });

  test('a link made before style priors opens as style "prior"', async () => {
    // The page opened link(FIRST), which has no style, and rewrote it with one.
    await page.goto(origin + link(FIRST));
    const status = await waitForHairstyle(page, { strands: FIRST.strands, recipe: { ...FIRST, style: 'prior' } });
    expect(status.hash).toContain('&style=prior&model=');
    // lil-gui's options carry their labels as values: 'prior (N(0, I), paper)'.
    expect(await controller('style').locator('select').inputValue()).toMatch(/^prior /);
  });

  test('a styled link sets the selector and draws the same strands twice, as tress generate does', async () => {
    await page.goto(origin + link(STYLED));
    const here = await waitForHairstyle(page, { strands: STYLED.strands, recipe: STYLED });
    expect(here.error).toBeNull();
    expect(here.hash).toContain('&style=curly&model=');
    expect(await controller('style').locator('select').inputValue()).toBe('curly');
    const mine = await saveHair('style-here.hair');
    const other = await newPage(browser, (line) => log.push(`[style] ${line}`));
    try {
      await other.goto(`${origin}/?backend=wasm${here.hash}`);
      await waitForHairstyle(other, { recipe: here.recipe });
      expect((await download(other, 'save .hair')).bytes.equals(mine.bytes)).toBe(true);
    } finally {
      await other.close();
    }
    expectLikePython(here.recipe as Recipe, parse(mine.name, mine.bytes), 'style');
  });

  test('choosing another style in the panel generates it and puts it in the link', async () => {
    const before = await saveHair();
    await controller('style').locator('select').selectOption('wavy');
    const status = await waitForHairstyle(page, { recipe: { ...STYLED, style: 'wavy' } });
    expect(status.hash).toContain('&style=wavy&model=');
    expect((await saveHair()).bytes.equals(before.bytes)).toBe(false);
  });

  test('a link made with other models opens its hairstyle and says so', async () => {
    await page.goto(origin + link({ ...STYLED, model_id: '0123456789abcdef' }));
    const status = await waitForHairstyle(page, { strands: STYLED.strands, recipe: STYLED });
    expect(status.error).toBeNull();
    expect(status.notice).toMatch(/^The recipe was made with model 0123456789ab\.\.\., not the installed [0-9a-f]{12}\.\.\.: this is its hairstyle on the installed models/);
    // The hash now names the models that drew it.
    expect(status.hash).not.toContain('model=0123456789abcdef');
    const { image, view } = await screenshot(page, 'other-models');
    expectDrawn(image, view, 'the hairstyle of a link made with other models');
    // A recipe of the installed models clears the notice.
    await page.goto(origin + link(STYLED));
    await expect.poll(async () => (await pageStatus(page)).notice, { timeout: 120_000 }).toBeNull();
    expect((await waitForHairstyle(page, { recipe: STYLED })).error).toBeNull();
  });
});

describe('a first visit on WASM', () => {
  test('the "?" button opens the help panel, which explains the three levels; its button and Escape close it', async () => {
    const help = page.locator('#help');
    expect(await help.isVisible()).toBe(false);
    await page.locator('#help-button').click();
    expect(await help.isVisible()).toBe(true);
    const text = (await help.textContent()) ?? '';
    for (const word of [/guide/i, /densification/i, /curl/i, /NeurIPS 2024/, /temperature/, /backend/]) expect(text).toMatch(word);
    await screenshot(page, 'help-open');
    await help.locator('button.close').click();
    expect(await help.isVisible()).toBe(false);
    await page.locator('#help-button').click();
    expect(await help.isVisible()).toBe(true);
    await page.keyboard.press('Escape');
    expect(await help.isVisible()).toBe(false);
  });

  test('every control of the panel has a tooltip', async () => {
    const titles = await page.locator('.lil-controller').evaluateAll((elements) =>
      elements.map((e) => ({ name: e.querySelector('.lil-name')?.textContent ?? '', title: e.getAttribute('title') ?? '' })));
    expect(titles.length).toBeGreaterThan(20);
    expect(titles.filter((t) => t.title.trim() === '').map((t) => t.name)).toEqual([]);
  });

  test('an example generates its style with seed 0 and the strand count kept, and the link follows', async () => {
    const before = await pageStatus(page);
    const strands = before.strands as number;
    for (const [label, style] of [['coily', 'coily'], ['long straight', 'long_straight']]) {
      await page.locator('.lil-gui.examples .lil-controller.lil-function button', { hasText: new RegExp(`^${label}$`) }).click();
      const status = await waitForHairstyle(page, { strands, recipe: { style, seed: 0, strands, curliness: 1, temperature: 1 } });
      expect(status.error).toBeNull();
      expect(status.hash).toMatch(new RegExp(`^#seed=0&strands=${strands}&.*&style=${style}&model=`));
      expect(await controller('style').locator('select').inputValue()).toBe(style);
      expect(await controller('hairstyle seed').locator('input').inputValue()).toBe('0');
      const { image, view } = await screenshot(page, `example-${style}`);
      expectDrawn(image, view, `the ${label} example`);
    }
  });

  test('copying the share link says so for a moment', async () => {
    await page.context().grantPermissions(['clipboard-read', 'clipboard-write'], { origin });
    const button = page.locator('.lil-controller.lil-function button', { hasText: /^copy share link$|^copied ✓$/ });
    await button.click();
    await expect.poll(() => button.textContent()).toBe('copied ✓');
    expect(await page.evaluate(() => navigator.clipboard.readText())).toBe(page.url());
    await expect.poll(() => button.textContent(), { timeout: 5_000 }).toBe('copy share link');
  });

  test('a typed strand count generates that many strands; one past the page\'s cap is refused', async () => {
    const field = controller('strand count').locator('input');
    await field.fill('1234');
    await field.press('Enter');
    const status = await waitForHairstyle(page, { strands: 1234 });
    expect(status.hash).toContain('strands=1234&');
    expect(await densityLabel()).toBe(1234);
    await field.fill('250000');
    await field.press('Enter');
    await expect.poll(async () => (await pageStatus(page)).error).toContain('strands must be an integer in 1..200,000, got 250000');
    // The hairstyle on screen stays.
    expect((await pageStatus(page)).strands).toBe(1234);
    await page.locator('#error button').click();
  });
});

type Camera = { position: number[]; target: number[]; damping: boolean };
type Vec = number[];
const sub = (a: Vec, b: Vec): Vec => a.map((v, i) => v - b[i]);
const norm = (a: Vec): number => Math.hypot(...a);
const unit = (a: Vec): Vec => a.map((v) => v / norm(a));

/** The camera's position and target now (the page keeps window.__tress.camera up to date). */
async function camera(): Promise<Camera> {
  const state = await page.evaluate(() => window.__tress.camera);
  if (state === null) throw new Error('The page publishes no camera');
  return state;
}

/** Where the camera looks from: the unit vector from the target to the camera. */
async function direction(): Promise<Vec> {
  const c = await camera();
  return unit(sub(c.position, c.target));
}

/** The middle of the view (the canvas). */
async function viewCentre(): Promise<{ x: number; y: number }> {
  const box = await page.locator('#viewport canvas').boundingBox();
  if (box === null) throw new Error('The page has no visible #viewport canvas');
  return { x: box.x + box.width / 2, y: box.y + box.height / 2 };
}

/** Drags across the view from its middle by `dx` pixels (orbits), in 10 steps; resolves after mouse up. */
async function drag(dx: number): Promise<void> {
  const { x, y } = await viewCentre();
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.move(x + dx, y, { steps: 10 });
  await page.mouse.up();
}

/** Presses a camera key with the focus on nothing (the page's body), as after a click into the view. */
async function cameraKey(key: string): Promise<void> {
  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
  await page.keyboard.press(key);
}

/**
 * Runs `act` (input that moves the camera), then polls the camera until it has not moved for
 * `quiet` ms; returns how long after `act` resolved the camera last moved (0 if it never did).
 */
async function settleTime(act: () => Promise<void>, quiet = 4_000): Promise<number> {
  await act();
  const released = Date.now();
  let last = await camera();
  let moved = released;
  let settledAt = Date.now();
  while (Date.now() - settledAt < quiet && Date.now() - released < 180_000) {
    await new Promise((resolve) => setTimeout(resolve, 100));
    const now = await camera();
    if (norm(sub(now.position, last.position)) > 1e-7 || norm(sub(now.target, last.target)) > 1e-7) {
      moved = Date.now();
      settledAt = moved;
    }
    last = now;
  }
  return moved - released;
}

function expectClose(actual: Vec, expected: Vec, tolerance: number, what: string): void {
  expect(norm(sub(actual, expected)), `${what}: ${JSON.stringify(actual)} against ${JSON.stringify(expected)}`)
    .toBeLessThanOrEqual(tolerance);
}

describe('the camera on WASM', () => {
  test('reset view (the R key and the button) returns the camera to the start view after an orbit', async () => {
    await drag(-300);
    const orbited = await camera();
    expect(norm(sub(orbited.position, startCamera.position))).toBeGreaterThan(0.1);
    await cameraKey('r');
    await expect.poll(async () => norm(sub((await camera()).position, startCamera.position))).toBeLessThan(1e-6);
    expectClose((await camera()).target, startCamera.target, 1e-9, 'target');
    await drag(200);
    const button = page.locator('.lil-gui.camera .lil-controller.lil-function button', { hasText: /^reset view \(R\)$/ });
    expect(await button.locator('..').locator('..').getAttribute('title')).toMatch(/reset view \(R\)/);
    await button.click();
    expectClose((await camera()).position, startCamera.position, 1e-6, 'position after the button');
  });

  test('F, S and B look at the head from the front, the left side and the back, at the same distance', async () => {
    const distance = norm(sub(startCamera.position, startCamera.target));
    for (const [key, expected] of [['f', [0, 0, 1]], ['s', [1, 0, 0]], ['b', [0, 0, -1]], ['F', [0, 0, 1]]] as const) {
      await cameraKey(key);
      expectClose(await direction(), [...expected], 1e-6, `direction after ${key}`);
      const c = await camera();
      expect(norm(sub(c.position, c.target))).toBeCloseTo(distance, 6);
    }
    await screenshot(page, 'camera-front');
    await page.locator('.lil-gui.camera button', { hasText: /^back \(B\)$/ }).click();
    expectClose(await direction(), [0, 0, -1], 1e-6, 'direction after the back button');
  });

  test('keys typed into the seed field do not move the camera', async () => {
    await cameraKey('r');
    const before = await camera();
    const recipe = (await pageStatus(page)).recipe;
    const field = controller('hairstyle seed').locator('input');
    await field.focus();
    for (const key of ['r', 'f', 's', 'b', 'B']) await field.press(key);
    expect(await camera()).toEqual(before);
    await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
    await nextFrames(page);
    const status = await pageStatus(page);
    expect(status.state).toBe('ready');
    expect(status.recipe).toEqual(recipe);
  });

  test('double-click on the view fits the camera to the hair\'s bounding box, keeping the direction', async () => {
    const show = controller('show').locator('select');
    if (await show.inputValue() !== 'dense') {
      await show.selectOption('dense');
      await nextFrames(page);
    }
    await cameraKey('s');
    // Zoom out first, so the framing has something to do.
    await page.mouse.move((await viewCentre()).x, (await viewCentre()).y);
    await page.mouse.wheel(0, 600);
    await expect.poll(async () => { const c = await camera(); return norm(sub(c.position, c.target)); })
      .toBeGreaterThan(norm(sub(startCamera.position, startCamera.target)) * 1.2);
    const { x, y } = await viewCentre();
    await page.mouse.dblclick(x, y);
    await nextFrames(page);
    // The hair's box from the saved hairstyle (the points drawn).
    const hair = parse('framed.hair', (await saveHair()).bytes);
    const low = [Infinity, Infinity, Infinity];
    const high = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < hair.points.length; i++) {
      low[i % 3] = Math.min(low[i % 3], hair.points[i]);
      high[i % 3] = Math.max(high[i % 3], hair.points[i]);
    }
    const centre = low.map((v, i) => (v + high[i]) / 2);
    const radius = norm(sub(high, low)) / 2;
    const box = await page.locator('#viewport canvas').boundingBox();
    const vertical = (30 / 2) * (Math.PI / 180);
    const half = Math.min(vertical, Math.atan(Math.tan(vertical) * box!.width / box!.height));
    const c = await camera();
    expectClose(c.target, centre, 1e-4, 'target');
    expect(norm(sub(c.position, c.target))).toBeCloseTo((1.1 * radius) / Math.sin(half), 3);
    expectClose(unit(sub(c.position, c.target)), [1, 0, 0], 1e-6, 'direction');
    const { image, view } = await screenshot(page, 'camera-framed');
    expectDrawn(image, view, 'the framed hair');
  });

  test('at 10,000 strands a 300 px orbit and a wheel zoom settle within 2 s of the input ending', async () => {
    await page.goto(origin + link({ ...FIRST, strands: 10_000 }));
    await waitForHairstyle(page, { strands: 10_000 });
    await nextFrames(page);
    const before = await camera();
    const orbit = await settleTime(() => drag(-300));
    const moved = await camera();
    expect(norm(sub(moved.position, before.position))).toBeGreaterThan(0.1);
    const zoom = await settleTime(async () => {
      const { x, y } = await viewCentre();
      await page.mouse.move(x, y);
      await page.mouse.wheel(0, -300);
    });
    const zoomed = await camera();
    expect(norm(sub(zoomed.position, zoomed.target))).toBeLessThan(norm(sub(moved.position, moved.target)));
    const frame = await page.evaluate(() => window.__tressFrameTime?.(1) ?? NaN);
    console.log(`camera at 10,000 strands: a 300 px orbit settled ${orbit} ms after mouse up, a wheel zoom ${zoom} ms`
      + ` after the wheel; one frame ${frame.toFixed(0)} ms, damping ${(await camera()).damping ? 'on' : 'off'}`);
    expect(orbit).toBeLessThanOrEqual(2_000);
    expect(zoom).toBeLessThanOrEqual(2_000);
  });
});

describe('start-up', () => {
  // How soon is a timing, which depends on the machine and its load (npm run bench measures it);
  // what the page promises is the order: the head comes before the models.
  test('the head is drawn while the models still load', async () => {
    // A page of its own (a fresh browser context: nothing cached) on a recipe not yet drawn anywhere.
    const fresh = await newPage(browser, (line) => log.push(line));
    try {
      await fresh.goto(origin + link({ seed: 11, strands: 5000 }));
      await fresh.waitForFunction(() => window.__tress.headDrawn !== null, null, { timeout: 30_000, polling: 20 });
      const { image, view } = await screenshot(fresh, 'head-first');
      const status = await pageStatus(fresh);
      // When the worker's models were ready: where the head used to start loading.
      await fresh.waitForFunction(() => window.__tress.backend !== '', null, { timeout: 120_000, polling: 50 });
      const modelsReady = await fresh.evaluate(() => performance.now());
      console.log(`head drawn ${status.headDrawn?.toFixed(0)} ms after navigation; `
        + `the models were ready by ${modelsReady.toFixed(0)} ms`);
      expect(status.error).toBeNull();
      expect(status.strands).toBe(0);
      expectDrawn(image, view, 'the head alone');
      expect(status.headDrawn).toBeLessThan(modelsReady);
    } finally {
      await fresh.close();
    }
  });
});

describe('the blankness check', () => {
  test('tells an empty view from a drawn one', async () => {
    const empty = await newPage(browser);
    try {
      // The page's background colour and nothing else, as a view before its first frame looks.
      await empty.setContent('<body style="margin:0;background:#1c1f26"><canvas id="c" style="width:100vw;height:100vh"></canvas></body>');
      const png = await empty.screenshot();
      const image = decodePng(png);
      const stats = luminance(image, middle({ x: 0, y: 0, width: image.width, height: image.height }));
      expect(stats.variance).toBeLessThan(MIN_VARIANCE);
      expect(stats.background).toBeGreaterThanOrEqual(MAX_BACKGROUND);
    } finally {
      await empty.close();
    }
  });
});
