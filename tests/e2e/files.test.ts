// Saving and opening in the file worker (issue 19, item 5): a 10,000-strand groom is opened and
// saved in every format with the progress line up and the page's timers running meanwhile, and each
// saved file holds the bytes the writers give in Node (the page wrote them on its own thread before).
import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, inject, test } from 'vitest';
import { WRITE_FORMATS, writeHairstyle } from '../../web/src/io/formats';
import type { Hairstyle } from '../../web/src/io/hairstyle';
import { decode, readVectors, type Encoded } from '../web/vectors';
import { download, launchBrowser, newPage, pageStatus, waitForHairstyle } from './harness.mjs';
import { link, parse } from './support';

const origin = inject('origin');
const COPIES = 100;

let browser: Browser;
let page: Page;

/** Curly_100 conformed to the head (tests/vectors/align.json) 100 times over, each copy moved by
 * under half a millimetre: 10,000 strands on the scalp, drawn as they are when opened. */
function groom(): Hairstyle {
  const curly = readVectors<{ cases: { offsets: number[]; conformed: Encoded }[] }>('align.json').cases[1];
  const points = decode(curly.conformed) as Float32Array;
  const n = curly.offsets.length - 1;
  const all = new Float32Array(points.length * COPIES);
  const offsets = new Uint32Array(n * COPIES + 1);
  for (let c = 0; c < COPIES; c++) {
    const shift = [Math.sin(c), Math.cos(3 * c), Math.sin(7 * c)].map((v) => 4e-4 * v);
    for (let i = 0; i < points.length; i++) all[c * points.length + i] = points[i] + shift[i % 3];
    for (let s = 1; s <= n; s++) offsets[c * n + s] = (c * points.length) / 3 + curly.offsets[s];
  }
  return { points: all, offsets, dropped: 0 };
}

interface Watch { ticks: Record<string, number>; labels: string[]; fractions: Record<string, number[]> }

/** Counts, per label of the progress line, the page's 5 ms timer ticks while it shows: a writer on
 * the page's thread would leave none. Every label shown is recorded, however briefly, and the
 * bar's fractions under it (none while it only spins). */
async function watchProgress(): Promise<void> {
  await page.evaluate(() => {
    const watch: Watch = { ticks: {}, labels: [], fractions: {} };
    (window as unknown as { progressWatch: Watch }).progressWatch = watch;
    const progress = document.getElementById('progress')!;
    const label = progress.querySelector('.label')!;
    const bar = progress.querySelector('progress')!;
    const record = (): void => {
      const text = label.textContent ?? '';
      if (progress.hidden) return;
      if (watch.labels.at(-1) !== text) watch.labels.push(text);
      if (bar.hasAttribute('value')) (watch.fractions[text] ??= []).push(bar.value);
    };
    new MutationObserver(record).observe(progress, { attributes: true, childList: true, subtree: true, characterData: true });
    setInterval(() => {
      if (progress.hidden) return;
      const text = label.textContent ?? '';
      watch.ticks[text] = (watch.ticks[text] ?? 0) + 1;
    }, 5);
  });
}

async function watched(): Promise<Watch> {
  return page.evaluate(() => (window as unknown as { progressWatch: Watch }).progressWatch);
}

beforeAll(async () => {
  browser = await launchBrowser();
  page = await newPage(browser);
  await page.goto(origin + link({ strands: 1000 }));
  await waitForHairstyle(page, { strands: 1000 });
  await watchProgress();
});

afterAll(async () => {
  await browser?.close();
});

describe('long file work runs off the page\'s thread, with progress', () => {
  // Text, the slowest to read.
  const opened = writeHairstyle('groom.obj', groom());
  const expected = parse('groom.obj', opened);

  test('a 10,000-strand groom opens with "Opening groom.obj…" while timers run', async () => {
    await page.setInputFiles('input[type=file]', { name: 'groom.obj', mimeType: 'text/plain', buffer: Buffer.from(opened) });
    const status = await waitForHairstyle(page, { recipe: null, strands: 100 * COPIES });
    expect(status.error).toBeNull();
    expect(status.stats).toMatch(/^groom\.obj \(opened\) · /);
    const watch = await watched();
    expect(watch.labels).toContain('Opening groom.obj…');
    expect(watch.ticks['Opening groom.obj…']).toBeGreaterThan(1);
  });

  for (const format of WRITE_FORMATS) {
    test(`saving ${format} shows progress and writes the bytes of the ${format} writer`, async () => {
      const saved = await download(page, `save ${format}`);
      expect(saved.name).toBe(`groom${format}`);
      expect(Buffer.compare(saved.bytes, Buffer.from(writeHairstyle(saved.name, expected)))).toBe(0);
      const watch = await watched();
      expect(watch.labels).toContain(`Saving groom${format}…`);
      // The text formats take long enough here for many ticks; a binary one may take less than one.
      if (format === '.usda' || format === '.obj') {
        expect(watch.ticks[`Saving groom${format}…`]).toBeGreaterThan(1);
        // The bar fills as the writer goes instead of spinning.
        expect(watch.fractions[`Saving groom${format}…`]?.some((f) => f > 0 && f < 1)).toBe(true);
      }
      expect((await pageStatus(page)).error).toBeNull();
    });
  }

  test('a file that fails to read is reported, naming it, and the groom stays', async () => {
    const before = await pageStatus(page);
    await page.setInputFiles('input[type=file]', { name: 'broken.obj', mimeType: 'text/plain', buffer: Buffer.from('v 0 0 0\nl 1 7\n') });
    await expect.poll(async () => (await pageStatus(page)).error, { timeout: 30_000 }).not.toBeNull();
    const after = await pageStatus(page);
    expect(after.error).toMatch(/^broken\.obj: /);
    expect(after.strands).toBe(before.strands);
    expect(after.stats).toBe(before.stats);
    expect((await watched()).labels).toContain('Opening broken.obj…');
  });
});
