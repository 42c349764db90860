// Issue 15 in chromium on WASM: a new hairstyle's guides on screen ahead of its strands, and the
// curliness slider and curl re-roll, which start from the hairstyle on screen (its bands, its
// densified features) instead of generating anew, giving a fresh page's hairstyle of the same
// recipe byte for byte, with the roots unmoved.
import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, inject, test } from 'vitest';
import { download, launchBrowser, newPage, pageStatus, waitForHairstyle } from './harness.mjs';
import { expectDrawn, link, parse, pictureDifference, screenshot } from './support';

const origin = inject('origin');
// Enough strands that they take seconds after the guides on any machine.
const MANY = { seed: 4, strands: 40_000, guides: 512 };
const SMALL = { seed: 3, strands: 1500, guides: 256 };

let browser: Browser;
let page: Page;
const log: string[] = [];

beforeAll(async () => {
  browser = await launchBrowser();
  page = await newPage(browser, (line) => log.push(line));
});

afterAll(async () => {
  await browser?.close();
});

/** The panel's controller named `name` (exactly). */
function controller(name: string) {
  return page.locator('.lil-controller').filter({ has: page.locator('.lil-name', { hasText: new RegExp(`^${name}$`) }) });
}

async function saveHair() {
  return parse('saved.hair', (await download(page, 'save .hair')).bytes);
}

describe('progressive display', () => {
  test('a new hairstyle shows its guides first, then its first strands as they are made, then all of them', async () => {
    await page.goto(origin + link(MANY));
    await page.waitForFunction(() => window.__tress.guidesShown !== null, null, { timeout: 300_000, polling: 20 });
    const early = await pageStatus(page);
    const { image, view } = await screenshot(page, 'interactive-guides-first');
    expect(early.state, 'the strands still to come').toBe('generating');
    expect(early.shownAt).toBeNull();
    expectDrawn(image, view, 'the guides ahead of the strands');
    // Then the first chunks of strands (16,384 a chunk, one a lane): some on screen, not all.
    await page.waitForFunction(() => window.__tress.strandsShown > 0, null, { timeout: 600_000, polling: 20 });
    const filling = await pageStatus(page);
    const part = await screenshot(page, 'interactive-strands-filling');
    // Not the state: on a quiet machine the last chunk can finish between the wait and this read
    // ('drawing'); what matters is that the whole hairstyle is not on screen yet.
    expect(filling.shownAt, 'the whole hairstyle not shown yet').toBeNull();
    expect(filling.strandsShown).toBeLessThan(MANY.strands);
    expectDrawn(part.image, part.view, 'the first chunks of strands');
    const done = await waitForHairstyle(page, { strands: MANY.strands, recipe: MANY }, 600_000);
    expect(done.guidesShown).toBe(early.guidesShown);
    expect(done.strandsShown).toBeGreaterThanOrEqual(filling.strandsShown);
    expect(done.strandsShown).toBeLessThan(MANY.strands);
    expect(done.shownAt).toBeGreaterThan(early.guidesShown ?? Infinity);
  });
});

describe('curliness and curl re-roll from the hairstyle on screen', () => {
  test('a curliness move gives what a fresh page of that recipe gives, byte for byte, roots unmoved', async () => {
    await page.goto(origin + link(SMALL));
    await waitForHairstyle(page, { strands: SMALL.strands, recipe: SMALL });
    const before = await saveHair();
    const generated = (await pageStatus(page)).sent.generate;
    const input = controller('curliness').locator('input');
    await input.fill('1.37');
    await input.press('Enter');
    const moved = await waitForHairstyle(page, { strands: SMALL.strands, recipe: { ...SMALL, curliness: 1.37 } });
    // No guides ahead of other curls: the hairstyle on screen stays until they come.
    expect(moved.guidesShown).toBeNull();
    expect(moved.sent.generate).toBe(generated);
    const after = await saveHair();
    for (let s = 0; s < SMALL.strands; s++) {
      const r = 3 * before.offsets[s];
      expect(Array.from(after.points.subarray(r, r + 3))).toEqual(Array.from(before.points.subarray(r, r + 3)));
    }
    // Shown at once from the mesh's curls, then the worker's strands drawn as they are.
    expect(moved.curlPreviews).toBe(1);
    const movedPicture = await screenshot(page, 'interactive-curliness-moved');
    await page.goto(origin + link({ ...SMALL, curliness: 1.37 }));
    await waitForHairstyle(page, { strands: SMALL.strands, recipe: { ...SMALL, curliness: 1.37 } });
    expect((await saveHair()).points).toEqual(after.points);
    const fresh = await screenshot(page, 'interactive-curliness-fresh');
    expect(pictureDifference(fresh.image, movedPicture.image, fresh.view), 'the moved hairstyle drawn as a fresh page draws it').toBeLessThan(0.05);
  });

  test('a curl re-roll gives what a fresh page of the re-rolled recipe gives, byte for byte, roots unmoved', async () => {
    const before = await saveHair();
    const seed = (await pageStatus(page)).recipe?.curl_seed;
    await page.locator('.lil-controller.lil-function button', { hasText: 're-roll curls' }).click();
    await page.waitForFunction((b) => window.__tress.recipe?.curl_seed !== b && document.body.dataset.state === 'ready', seed,
      { timeout: 300_000, polling: 50 });
    const rolled = await pageStatus(page);
    // Only the curl graphs ran: no stage of the guides or of densify.
    expect(Object.keys(rolled.timings)).not.toContain('guide_curves');
    expect(rolled.timings.densify).toBe(0);
    const after = await saveHair();
    let moved = 0;
    for (let s = 0; s < SMALL.strands; s++) {
      const r = 3 * before.offsets[s];
      expect(Array.from(after.points.subarray(r, r + 3))).toEqual(Array.from(before.points.subarray(r, r + 3)));
      if (after.points[r + 3 * 50] !== before.points[r + 3 * 50]) moved++;
    }
    expect(moved).toBeGreaterThan(SMALL.strands / 2);
    // The re-rolled curls came to the mesh: curliness moves along them at once.
    await controller('curliness').locator('input').fill('0.8');
    await controller('curliness').locator('input').press('Enter');
    const curlier = await waitForHairstyle(page, { strands: SMALL.strands, recipe: { curliness: 0.8, curl_seed: rolled.recipe?.curl_seed } });
    expect(curlier.curlPreviews).toBe(rolled.curlPreviews + 1);
    await controller('curliness').locator('input').fill('1.37');
    await controller('curliness').locator('input').press('Enter');
    await waitForHairstyle(page, { strands: SMALL.strands, recipe: { curliness: 1.37, curl_seed: rolled.recipe?.curl_seed } });
    await page.goto(origin + link({ ...SMALL, curliness: 1.37, curl_seed: rolled.recipe?.curl_seed }));
    await waitForHairstyle(page, { strands: SMALL.strands, recipe: rolled.recipe ?? {} });
    expect((await saveHair()).points).toEqual(after.points);
    expect(log.filter((line) => line.startsWith('[page error]'))).toEqual([]);
  });
});
