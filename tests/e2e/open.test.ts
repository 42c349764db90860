// Opening real hairstyles in chromium (issue 16, item 4): a file in another frame and unit is fitted
// and conformed to the head as `tress align` does (the saved strands are Python's,
// tests/vectors/align.json), and a partial swatch is refused with a way to go on: the hairstyle on
// screen stays until the user says "fit anyway"; a larger groom is fitted in a worker, with
// progress. One page for the file, tests in order.
import { readFileSync } from 'node:fs';
import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, inject, test } from 'vitest';
import { writeHairstyle } from '../../web/src/io/formats';
import { decode, type Encoded, readVectors } from '../web/vectors';
import { download, launchBrowser, newPage, pageStatus, waitForHairstyle } from './harness.mjs';
import { expectDrawn, keep, link, parse, screenshot } from './support';

const origin = inject('origin');
const FIRST = { seed: 3, strands: 1500, guides: 256 };

interface Case { name: string; offsets: number[]; points: Encoded; conformed: Encoded }
const cases = readVectors<{ cases: Case[] }>('align.json').cases;
const [BANGS, , SWATCH] = cases;

let browser: Browser;
let page: Page;

beforeAll(async () => {
  browser = await launchBrowser();
  page = await newPage(browser);
  await page.goto(origin + link(FIRST));
  await waitForHairstyle(page, { strands: FIRST.strands });
});

afterAll(async () => {
  await browser?.close();
});

/** The largest distance of a saved hairstyle's coordinates from Python's conformed ones, metres. */
async function fromPython(expected: Case): Promise<number> {
  const saved = await download(page, 'save .hair');
  const h = parse(saved.name, saved.bytes);
  expect(Array.from(h.offsets)).toEqual(expected.offsets);
  const python = decode(expected.conformed);
  let worst = 0;
  for (let i = 0; i < python.length; i++) worst = Math.max(worst, Math.abs(h.points[i] - python[i]));
  return worst;
}

/** The 20-strand swatch of Curly_100.ply, as a .ply in the scan's millimetres. */
function swatch(): { name: string; mimeType: string; buffer: Buffer } {
  const h = { points: decode(SWATCH.points) as Float32Array, offsets: Uint32Array.from(SWATCH.offsets), dropped: 0 };
  const bytes = writeHairstyle('swatch.ply', h);
  keep('swatch.ply', bytes);
  return { name: 'swatch.ply', mimeType: 'application/octet-stream', buffer: Buffer.from(bytes) };
}

/** Curly_100.ply's strands `copies` times over, each copy shifted by a millimetre: a larger groom in the scan's frame. */
function tiled(copies: number): { name: string; mimeType: string; buffer: Buffer } {
  const [, curly] = cases;
  const points = decode(curly.points) as Float32Array;
  const n = curly.offsets.length - 1;
  const all = new Float32Array(points.length * copies);
  const offsets = new Uint32Array(n * copies + 1);
  for (let c = 0; c < copies; c++) {
    for (let i = 0; i < points.length; i++) all[c * points.length + i] = points[i] + (i % 3 === 2 ? c % 10 : 0);
    for (let s = 1; s <= n; s++) offsets[c * n + s] = (c * points.length) / 3 + curly.offsets[s];
  }
  const bytes = writeHairstyle('groom.ply', { points: all, offsets, dropped: 0 });
  return { name: 'groom.ply', mimeType: 'application/octet-stream', buffer: Buffer.from(bytes) };
}

describe('opening real hairstyles', () => {
  test('a CT2Hair scan (millimetres, +X up) is fitted and conformed as tress align does', async () => {
    await page.setInputFiles('input[type=file]', 'tests/fixtures/hairutil/Bangs_100.data');
    const opened = await waitForHairstyle(page, { recipe: null, strands: 100 });
    expect(opened.error).toBeNull();
    expect(opened.stats).toMatch(/^Bangs_100\.data \(opened; fitted onto the scalp: up \+x, front -y, scale 0\.00116, /);
    const { image, view } = await screenshot(page, 'opened-bangs');
    expectDrawn(image, view, 'the fitted Bangs_100');
    // tests/web/align.test.ts: within 2e-7 m in Node; the .hair holds float32.
    expect(await fromPython(BANGS)).toBeLessThan(1e-5);
  });

  test('a partial swatch is refused with a way to go on, and the hairstyle on screen stays', async () => {
    const before = await pageStatus(page);
    await page.setInputFiles('input[type=file]', swatch());
    await expect.poll(async () => (await pageStatus(page)).error, { timeout: 30_000 }).not.toBeNull();
    const refused = await pageStatus(page);
    expect(refused.error).toMatch(/^swatch\.ply does not look like a whole hairstyle: the roots cover 8% of the scalp \(a whole hairstyle covers 50% or more\): a partial hairstyle is scaled to fill the scalp/);
    expect(refused.state).toBe('ready');
    expect(refused.strands).toBe(before.strands);
    expect(refused.stats).toBe(before.stats);
    const { image, view } = await screenshot(page, 'swatch-refused');
    expectDrawn(image, view, 'the hairstyle kept on screen');
    expect(await fromPython(BANGS)).toBeLessThan(1e-5);

    // Dismissed: nothing changes.
    await page.locator('#error button[aria-label=Dismiss]').click();
    expect((await pageStatus(page)).error).toBeNull();
    expect((await pageStatus(page)).stats).toBe(before.stats);
  });

  test('"fit anyway" opens the swatch, fitted as tress align fits it', async () => {
    await page.setInputFiles('input[type=file]', swatch());
    await expect.poll(async () => (await pageStatus(page)).error, { timeout: 30_000 }).not.toBeNull();
    await page.locator('#error button.action', { hasText: 'fit anyway' }).click();
    const opened = await waitForHairstyle(page, { recipe: null, strands: 20 });
    expect(opened.error).toBeNull();
    expect(opened.stats).toMatch(/^swatch\.ply \(opened; fitted onto the scalp: up \+x, front -y, /);
    const { image, view } = await screenshot(page, 'swatch-fitted');
    expectDrawn(image, view, 'the fitted swatch');
    // The fit's solver tolerance on so few roots (tests/web/align.test.ts: 7e-6 m).
    expect(await fromPython(SWATCH)).toBeLessThan(2e-5);
  });
});

test('a larger groom is fitted off the page\'s thread, with progress', async () => {
  // Timer ticks while the progress line shows: none could run if the fit held the page's thread.
  await page.evaluate(() => {
    const state = { ticks: 0, labels: [] as string[] };
    (window as unknown as { fitWatch: typeof state }).fitWatch = state;
    const progress = document.getElementById('progress')!;
    setInterval(() => {
      if (progress.hidden) return;
      state.ticks++;
      const label = progress.querySelector('.label')?.textContent ?? '';
      if (!state.labels.includes(label)) state.labels.push(label);
    }, 5);
  });
  await page.setInputFiles('input[type=file]', tiled(20));
  const opened = await waitForHairstyle(page, { recipe: null, strands: 2000 });
  expect(opened.error).toBeNull();
  expect(opened.stats).toMatch(/^groom\.ply \(opened; fitted onto the scalp: up \+x, front \+z, /);
  const watch = await page.evaluate(() => (window as unknown as { fitWatch: { ticks: number; labels: string[] } }).fitWatch);
  expect(watch.labels).toContain('Fitting groom.ply onto the scalp…');
  expect(watch.ticks).toBeGreaterThan(1);
});

test('the fixture read here is the one the vectors were made from', () => {
  const h = parse('Bangs_100.data', readFileSync('tests/fixtures/hairutil/Bangs_100.data'));
  expect(Array.from(h.points)).toEqual(Array.from(decode(BANGS.points)));
});
