// Drawing that adapts to the renderer (issue 19, item 3), in chromium on SwiftShader, where a
// frame of 10,000 strands takes seconds: while the camera moves or the curliness slider is
// dragged a frame draws a share of the strands, at rest the whole hairstyle fills in, and a drag
// through ten values sends a few recompose requests, the last with the slider's last value.
import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, inject, test } from 'vitest';
import { launchBrowser, newPage, pageStatus, waitForHairstyle } from './harness.mjs';
import { expectDrawn, link, screenshot } from './support';

const origin = inject('origin');
const RECIPE = { seed: 3, strands: 10_000, guides: 256 };

let browser: Browser;
let page: Page;
const errors: string[] = [];

beforeAll(async () => {
  browser = await launchBrowser();
  page = await newPage(browser, (line) => {
    if (line.startsWith('[page error]')) errors.push(line);
  });
  await page.goto(origin + link(RECIPE));
  await waitForHairstyle(page, { strands: RECIPE.strands });
});

afterAll(async () => {
  await browser?.close();
});

type Frame = { share: number; step: number; lightFrames: number; fillFrames: number };

async function frame(): Promise<Frame> {
  const state = (await pageStatus(page)).frame as Frame | null;
  if (state === null) throw new Error('The page publishes no frame');
  return state;
}

/** Waits until the whole hairstyle is on screen again; returns the ms it took from `since`. */
async function whole(since: number): Promise<number> {
  await page.waitForFunction(() => window.__tress.frame?.share === 1 && document.body.dataset.state === 'ready', null,
    { timeout: 120_000, polling: 50 });
  return Date.now() - since;
}

async function centre(): Promise<{ x: number; y: number }> {
  const box = await page.locator('#viewport canvas').boundingBox();
  if (box === null) throw new Error('The page has no visible #viewport canvas');
  return { x: box.x + box.width / 2, y: box.y + box.height / 2 };
}

describe('adaptive drawing on SwiftShader at 10,000 strands', () => {
  test('a frame here cannot draw every strand in time, so a moving frame draws a share of them', async () => {
    await whole(Date.now());
    // The step follows the first frame's GPU time, known once that frame is done.
    await page.waitForFunction(() => (window.__tress.frame?.step ?? 1) < 1, null, { timeout: 60_000, polling: 50 });
    const state = await frame();
    console.log(`10,000 strands: a moving frame draws ${(100 * state.step).toFixed(1)} % of the strands`);
    expect(state.step).toBeLessThan(1);
  });

  test('an orbit draws a share of the strands while the pointer moves and all of them once it rests', async () => {
    const before = await frame();
    const { x, y } = await centre();
    await page.mouse.move(x, y);
    await page.mouse.down();
    const start = Date.now();
    await page.mouse.move(x - 300, y, { steps: 10 });
    const during = await frame();
    const dragged = Date.now() - start;
    await page.mouse.up();
    const released = Date.now();
    expect(during.share).toBeLessThan(1);
    expect(during.lightFrames).toBeGreaterThan(before.lightFrames);
    const after = await whole(released);
    const rested = await frame();
    expect(rested.fillFrames).toBeGreaterThan(before.fillFrames);
    console.log(`orbit of 300 px in 10 steps: ${dragged} ms for the moves, ${during.lightFrames - before.lightFrames} light `
      + `frames; all strands on screen ${after} ms after mouse up, in ${rested.fillFrames - before.fillFrames} frames`);
    const { image, view } = await screenshot(page, 'adaptive-orbited');
    expectDrawn(image, view, 'the hair after an orbit');
  });

  test('a 10-step curliness drag sends a few recompose requests and ends on the last value, drawn whole', async () => {
    const curliness = page.locator('.lil-controller').filter({ has: page.locator('.lil-name', { hasText: /^curliness$/ }) });
    const box = await curliness.locator('.lil-slider').boundingBox();
    if (box === null) throw new Error('The curliness slider is not visible');
    const before = await pageStatus(page);
    const y = box.y + box.height / 2;
    await page.mouse.move(box.x + 0.5 * box.width, y);
    await page.mouse.down();
    const start = Date.now();
    // Ten values, 0.04 of the slider apart: 1.0 down to 0.2.
    for (let i = 1; i <= 10; i++) await page.mouse.move(box.x + (0.5 - 0.04 * i) * box.width, y);
    const dragged = Date.now() - start;
    await page.mouse.up();
    const released = Date.now();
    const releasedAt = await page.evaluate(() => performance.now());
    const value = Number(await curliness.locator('input').inputValue());
    expect(value).toBeCloseTo(0.2, 1);
    // The last value on screen from the mesh's curls (at or before mouse up), then the worker's strands.
    await page.waitForFunction(() => window.__tress.shownAt !== null, null, { timeout: 120_000, polling: 5 });
    const shownAt = (await pageStatus(page)).shownAt ?? NaN;
    await page.waitForFunction((v) => window.__tress.recipe?.curliness === v, value, { timeout: 120_000, polling: 20 });
    const answered = Date.now() - released;
    const done = await whole(released);
    const status = await pageStatus(page);
    const sent = status.sent.recompose - before.sent.recompose;
    console.log(`curliness drag of 10 steps at 10,000 strands: ${dragged} ms for the moves, ${sent} recompose requests, `
      + `${status.curlPreviews - before.curlPreviews} shown from the mesh's curls; the last value on screen `
      + `${Math.max(Math.round(shownAt - releasedAt), 0)} ms after mouse up, the worker's strands ${answered} ms, whole ${done} ms after`);
    expect(status.curlPreviews - before.curlPreviews, 'moves shown at once from the curls').toBeGreaterThanOrEqual(1);
    expect(status.recipe?.curliness).toBe(value);
    expect(status.error).toBeNull();
    expect(sent).toBeGreaterThanOrEqual(1);
    expect(sent).toBeLessThan(10);
    expect(status.sent.generate).toBe(before.sent.generate);
    expect(status.strands).toBe(RECIPE.strands);
    expect(errors).toEqual([]);
  });
});
