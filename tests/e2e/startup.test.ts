// The head from the first paint (issue 19, item 5): index.html shows a picture of the head as the
// start view sees it (web/public/head.webp, tests/e2e/headPicture.mjs) until the page has drawn the
// head itself, and the picture is what the page then draws, so it stands in for the head unseen.
import type { Browser, Page } from 'playwright-core';
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { launchBrowser, newPage } from './harness.mjs';

const origin = inject('origin');
/** Luminance steps (0..255) a pixel may differ from the background and still count as background. */
const BACKGROUND_STEPS = 8;

let browser: Browser;
let page: Page;

beforeAll(async () => {
  browser = await launchBrowser();
  page = await newPage(browser);
  // Without the generation graphs the page draws the head alone, however long the test takes.
  await page.route('**/*.onnx', (route) => route.abort());
});

afterAll(async () => {
  await browser?.close();
});

/** Mean |difference| (0..255 per channel) between the view's pixels and the picture placed as
 * style.css places it, over the pixels where either is not the background; the picture moved
 * `shift` px to the right. */
async function pictureDifference(shift: number): Promise<{ mean: number; pixels: number }> {
  return page.evaluate(async ({ shift, steps }) => {
    const view = document.querySelector<HTMLCanvasElement>('#viewport canvas')!;
    const { width, height } = view.getBoundingClientRect();
    const picture = new Image();
    picture.src = 'head.webp';
    await picture.decode();
    const pixels = (draw: (context: OffscreenCanvasRenderingContext2D) => void): Uint8ClampedArray => {
      const canvas = new OffscreenCanvas(Math.round(width), Math.round(height));
      const context = canvas.getContext('2d')!;
      draw(context);
      return context.getImageData(0, 0, canvas.width, canvas.height).data;
    };
    const drawn = pixels((c) => c.drawImage(view, 0, 0, width, height));
    const side = height * (picture.width / picture.height);
    const shown = pixels((c) => {
      c.fillStyle = getComputedStyle(document.body).backgroundColor;
      c.fillRect(0, 0, width, height);
      c.drawImage(picture, (width - side) / 2 + shift, 0, side, height);
    });
    const background = [drawn[0], drawn[1], drawn[2]];
    const away = (data: Uint8ClampedArray, i: number): boolean => [0, 1, 2].some((k) => Math.abs(data[i + k] - background[k]) > steps);
    let sum = 0;
    let count = 0;
    for (let i = 0; i < drawn.length; i += 4) {
      if (!away(drawn, i) && !away(shown, i)) continue;
      for (let k = 0; k < 3; k++) sum += Math.abs(drawn[i + k] - shown[i + k]);
      count++;
    }
    return { mean: sum / (3 * Math.max(count, 1)), pixels: count };
  }, { shift, steps: BACKGROUND_STEPS });
}

test('the picture of the head is on the first paint and gone once the page has drawn the head', async () => {
  await page.goto(`${origin}/?backend=wasm`);
  await page.waitForFunction(() => window.__tress.headDrawn !== null, null, { timeout: 60_000, polling: 20 });
  expect(await page.locator('#head-picture').count()).toBe(0);
  // When it was on screen (Element Timing, index.html's elementtiming attribute): before the head.
  const shown = await page.evaluate(() => new Promise<number | null>((resolve) => {
    new PerformanceObserver((list) => {
      for (const entry of list.getEntries() as PerformanceEntry[] & { identifier?: string; renderTime?: number }[]) {
        if (entry.identifier === 'head-picture') resolve(entry.renderTime ?? null);
      }
    }).observe({ type: 'element', buffered: true });
    setTimeout(() => resolve(null), 2_000);
  }));
  const drawn = await page.evaluate(() => window.__tress.headDrawn ?? 0);
  console.log(`head picture shown ${shown?.toFixed(0)} ms after navigation, the head drawn ${drawn.toFixed(0)} ms`);
  expect(shown).not.toBeNull();
  expect(shown).toBeLessThan(drawn);
});

test('the picture is what the page draws of the head from the start view', async () => {
  const same = await pictureDifference(0);
  const moved = await pictureDifference(12);
  console.log(`head picture against the drawn head: ${same.mean.toFixed(2)} per channel over ${same.pixels} px; moved 12 px: ${moved.mean.toFixed(2)}`);
  expect(same.pixels).toBeGreaterThan(10_000);
  expect(same.mean).toBeLessThan(moved.mean / 3);
});
