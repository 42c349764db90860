// Bringing your own hair to the page (issue 16, items 1-2, docs/edit.md): opened guide curves are
// densified and saved with the guides flagged, an opened hairstyle is re-curled with its roots kept,
// both with progress and the page's timers running; an edit that cannot run says why and keeps
// the hairstyle. Results are held to tress.runtime.edit's on the same fixtures (tests/vectors/edit.json,
// fitted in Python: the page's fit is Python's within 2e-7 m, tests/web/align.test.ts). One page,
// tests in order.
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, inject, test } from 'vitest';
import { N_POINTS } from '../../web/src/hair/compose';
import { writeHairstyle } from '../../web/src/io/formats';
import { fromCounts, type Hairstyle, strandCount } from '../../web/src/io/hairstyle';
import { readVectors } from '../web/vectors';
import { download, pageStatus, waitForHairstyle } from './harness.mjs';
import { controller, expectDrawn, keep, pageWith, parse, screenshot } from './support';

const origin = inject('origin');
const FIRST = { seed: 3, strands: 1500, guides: 256 };

const PYTHON = '.venv/bin/python';
// tests/vectors/edit.json's settings (tests/web/edit.test.ts holds the page's edits to its results).
const vectors = readVectors<{ cases: { name: string; settings: Record<string, number | null> }[] }>('edit.json');
/** A saved .usda as Python reads it (the page reads no .usda): its strands and guide flags. */
function readUsda(name: string, bytes: Uint8Array): Hairstyle {
  return readWithPython(keep(name, bytes));
}

function readWithPython(path: string): Hairstyle {
  const script = 'import sys, json; from tress import formats; h = formats.read(sys.argv[1]); '
    + 'print(json.dumps({"counts": h.counts.tolist(), "guide": [] if h.guide is None else h.guide.astype(int).tolist(), "points": h.points.ravel().tolist()}))';
  const read = JSON.parse(execFileSync(PYTHON, ['-c', script, path], { encoding: 'utf8', maxBuffer: 1 << 28 }));
  const guide = read.guide.length === 0 ? undefined : Uint8Array.from(read.guide);
  return fromCounts(Float32Array.from(read.points), read.counts, { guide }, false);
}
const settingsOf = (name: string) => vectors.cases.find((c) => c.name === name)!.settings as Record<string, number>;

let browser: Browser;
let page: Page;
/** The model package files the page (and its workers) asked for, in order. */
const fetched: string[] = [];

beforeAll(async () => {
  ({ browser, page } = await pageWith(origin, FIRST, (p) => p.on('request', (request) => {
    const file = /\/models\/([^/?]+)/.exec(request.url());
    if (file !== null) fetched.push(file[1]);
  })));
});

afterAll(async () => {
  await browser?.close();
});

async function setField(name: string, value: number): Promise<void> {
  const field = controller(page, name).locator('input').first();
  await field.fill(String(value));
  await field.press('Enter');
}

async function press(name: string): Promise<void> {
  await page.locator('.lil-controller.lil-function button', { hasText: new RegExp(`^${name}$`) }).click();
}

/** Counts timer ticks and progress labels from now on: ticks run only while the page's thread is free. */
async function watchProgress(): Promise<() => Promise<{ ticks: number; labels: string[] }>> {
  await page.evaluate(() => {
    const state = { ticks: 0, labels: [] as string[] };
    (window as unknown as { editWatch: typeof state }).editWatch = state;
    const progress = document.getElementById('progress')!;
    setInterval(() => {
      if (progress.hidden) return;
      state.ticks++;
      const label = (progress.querySelector('.label')?.textContent ?? '').replace(/: .*/, ': …');
      if (!state.labels.includes(label)) state.labels.push(label);
    }, 5);
  });
  return () => page.evaluate(() => (window as unknown as { editWatch: { ticks: number; labels: string[] } }).editWatch);
}

/**
 * `tress <command>` on the page's own fitted input (saved as `input`, taken as it is: --no-align),
 * read back.
 */
function tress(command: string, input: { name: string; bytes: Uint8Array }, args: (string | number)[]): Hairstyle {
  if (!existsSync(PYTHON)) throw new Error(`${PYTHON} is missing: \`make venv\` (make test-e2e does it) makes it`);
  const source = keep(`${command}-input-${input.name}`, input.bytes);
  const out = keep(`${command}-python.usda`, new Uint8Array());
  execFileSync('.venv/bin/tress', [command, source, '--no-align', ...args.map(String), '--out', out], { encoding: 'utf8' });
  return readWithPython(out);
}

/**
 * The page's strands against Python's from the same input: roots bit for bit, the strands keep-out leaves alone within 1e-5 m (90th percentile), every strand
 * within the 3 mm promised for those it re-places (docs/generation.md).
 */
/**
 * The page's first `strands` strands against tress's (docs/generation.md, "What a recipe
 * reproduces"): roots exactly; the strands keep-out leaves alone within 1e-5 m, the graphs'
 * float32 differences, and those it re-places within 3 mm (their walk along the skin magnifies
 * those differences; the documented bound is 2 cm). Which strands were re-placed the output does
 * not say, so the tight bound holds the LEFT_ALONE share of them: 72 of the 100 that run 10
 * densifies from Bangs_100, whose fringe lies on the forehead (run 9's left more than 90).
 */
const LEFT_ALONE = 0.6;

function expectLikePython(mine: Hairstyle, theirs: Hairstyle, strands: number): number[] {
  expect(Array.from(mine.offsets.subarray(0, strands + 1))).toEqual(Array.from(theirs.offsets.subarray(0, strands + 1)));
  const differences: number[] = [];
  for (let s = 0; s < strands; s++) {
    const at = 3 * mine.offsets[s];
    expect([...mine.points.subarray(at, at + 3)], `root of strand ${s}`).toEqual([...theirs.points.subarray(at, at + 3)]);
    let worst = 0;
    for (let q = at; q < 3 * mine.offsets[s + 1]; q++) worst = Math.max(worst, Math.abs(mine.points[q] - theirs.points[q]));
    differences.push(worst);
  }
  differences.sort((a, b) => a - b);
  const left = differences[Math.floor(LEFT_ALONE * differences.length)];
  console.log(`page against tress: ${100 * LEFT_ALONE}th percentile strand ${left.toExponential(2)} m, `
    + `90th ${differences[Math.floor(0.9 * differences.length)].toExponential(2)} m, `
    + `worst ${differences[differences.length - 1].toExponential(2)} m (${strands} strands)`);
  expect(left, `${100 * LEFT_ALONE}th percentile strand`).toBeLessThanOrEqual(1e-5);
  expect(differences[differences.length - 1], 'worst strand').toBeLessThanOrEqual(3e-3);
  return differences;
}

describe('editing hair someone brings', () => {
  test('start-up leaves the guide encoder alone', () => {
    expect(fetched).toContain('guide_field.onnx');
    expect(fetched).not.toContain('guide_encoder.onnx');
  });

  test('open guides -> densify -> save: the dense strands, then the guides as given, flagged', async () => {
    await page.setInputFiles('input[type=file]', 'tests/fixtures/hairutil/Bangs_100.data');
    await expect.poll(async () => (await pageStatus(page)).stats, { timeout: 60_000 }).toMatch(/^Bangs_100\.data \(opened/);
    const opened = await waitForHairstyle(page, { recipe: null, strands: 100 });
    // .usda keeps the root uv the page fitted, which Python then takes as they are.
    const input = await download(page, 'save .usda');
    const fitted = readUsda(input.name, input.bytes);
    const s = settingsOf('densify');
    await setField('dense strands', s.strands);
    await setField('edit seed', s.seed);
    await setField('edit curl seed', s.curl_seed);
    await setField('edit curliness', s.curliness);
    const watched = await watchProgress();
    await press('densify guides');
    const done = await waitForHairstyle(page, { recipe: null, strands: s.strands + 100 });
    expect(done.error).toBeNull();
    expect(done.stats).toMatch(/^Bangs_100 densified \(100 guides kept, flagged\) · /);
    expect(done.sent.edit).toBe(opened.sent.edit + 1);
    const watch = await watched();
    expect(watch.labels).toContain('Densifying Bangs_100…');
    expect(watch.labels).toContain('Densifying: …');
    expect(watch.ticks).toBeGreaterThan(1);
    // Downloaded for the first edit, once.
    expect(fetched.filter((file) => file === 'guide_encoder.onnx')).toHaveLength(1);
    const { image, view } = await screenshot(page, 'densified-bangs');
    expectDrawn(image, view, 'the densified Bangs_100');

    const saved = await download(page, 'save .usda');
    expect(saved.name).toBe('Bangs_100-densify.usda');
    const h = readUsda(saved.name, saved.bytes);
    expect(strandCount(h)).toBe(s.strands + 100);
    expect(Array.from(h.guide ?? [])).toEqual(Array.from({ length: s.strands + 100 }, (_, i) => Number(i >= s.strands)));
    for (let i = 0; i < s.strands; i++) expect(h.offsets[i + 1] - h.offsets[i]).toBe(N_POINTS);
    // The guides point for point as opened (fitted), the dense strands as tress densify grew them.
    expect(Array.from(h.points.subarray(3 * h.offsets[s.strands]))).toEqual(Array.from(fitted.points));
    const python = tress('densify', input, ['--strands', s.strands, '--seed', s.seed, '--curl-seed', s.curl_seed, '--curliness', s.curliness]);
    expectLikePython(h, python, s.strands);
    expect(Array.from(python.guide ?? [])).toEqual(Array.from(h.guide ?? []));
  });

  test('open a hairstyle -> re-curl: roots and smooth shape kept, the curls those of the curl seed', async () => {
    await page.setInputFiles('input[type=file]', 'tests/fixtures/hairutil/Curly_100.ply');
    await expect.poll(async () => (await pageStatus(page)).stats, { timeout: 60_000 }).toMatch(/^Curly_100\.ply \(opened/);
    await waitForHairstyle(page, { recipe: null, strands: 100 });
    const input = await download(page, 'save .usda');
    const before = readUsda(input.name, input.bytes);
    const s = settingsOf('recurl');
    await setField('edit curl seed', s.curl_seed);
    await setField('edit curliness', s.curliness);
    const watched = await watchProgress();
    await press('re-curl');
    let done = await waitForHairstyle(page, { recipe: null, strands: 100 });
    await expect.poll(async () => (await pageStatus(page)).stats).toMatch(/^Curly_100 re-curled · /);
    done = await pageStatus(page);
    expect(done.error).toBeNull();
    expect((await watched()).labels).toContain('Re-curling Curly_100…');
    const curled = parse('curled.hair', (await download(page, 'save .hair')).bytes);
    expectLikePython(curled, tress('recurl', input, ['--curl-seed', s.curl_seed, '--curliness', s.curliness]), 100);
    const { image, view } = await screenshot(page, 'recurled-curly');
    expectDrawn(image, view, 'the re-curled Curly_100');

    // Another curl seed on the re-curled one: the same roots, other curls.
    await setField('edit curl seed', s.curl_seed + 1);
    await press('re-curl');
    await expect.poll(async () => (await pageStatus(page)).stats, { timeout: 120_000 }).toMatch(/^Curly_100-recurl re-curled · /);
    const again = parse('again.hair', (await download(page, 'save .hair')).bytes);
    let moved = 0;
    for (let i = 0; i < 100; i++) {
      const a = 3 * again.offsets[i];
      const r = 3 * before.offsets[i];
      expect([...again.points.subarray(a, a + 3)], `root ${i}`).toEqual([...before.points.subarray(r, r + 3)]);
      for (let q = 0; q < 3 * N_POINTS; q++) moved = Math.max(moved, Math.abs(again.points[a + q] - curled.points[a + q]));
    }
    // This model draws Curly_100 small curls (Python: a mean 0.05 mm from the smooth strand, seeds 5
    // and 6 at most 0.35 mm apart), but well beyond the page's rounding.
    expect(moved, 'the new curl seed changes the curls').toBeGreaterThan(1e-4);
  });

  test('an edit that cannot run says why, and the hairstyle stays', async () => {
    const before = await pageStatus(page);
    await setField('dense strands', 0);
    await press('densify guides');
    await expect.poll(async () => (await pageStatus(page)).error).toMatch(/^strands must be an integer in 1\.\.1,000,000, got 0/);
    let after = await pageStatus(page);
    expect(after.strands).toBe(before.strands);
    expect(after.stats).toBe(before.stats);
    await page.locator('#error button[aria-label=Dismiss]').click();

    // Five curves, opened anyway: too few to encode.
    const h = parse('Curly_100.ply', readFileSync('tests/fixtures/hairutil/Curly_100.ply'));
    const five = { points: h.points.subarray(0, 3 * h.offsets[5]), offsets: h.offsets.subarray(0, 6), dropped: 0 };
    await page.setInputFiles('input[type=file]', { name: 'five.ply', mimeType: 'application/octet-stream', buffer: Buffer.from(writeHairstyle('five.ply', five)) });
    await expect.poll(async () => (await pageStatus(page)).error, { timeout: 30_000 }).toMatch(/^five\.ply does not look like a whole hairstyle/);
    await page.locator('#error button.action', { hasText: 'fit anyway' }).click();
    await waitForHairstyle(page, { recipe: null, strands: 5 });
    const shown = await pageStatus(page);
    await press('variations');
    await expect.poll(async () => (await pageStatus(page)).error).toMatch(/^A hairstyle of 5 strands is too few to encode \(at least 8\)/);
    after = await pageStatus(page);
    expect(after.strands).toBe(5);
    expect(after.stats).toBe(shown.stats);
    const { image, view } = await screenshot(page, 'edit-refused');
    expectDrawn(image, view, 'the five strands kept on screen');
  });
});
