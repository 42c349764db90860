// Helpers of the e2e tests (not of the scripts, which share harness.mjs): links, screenshots that
// must show something, and the page's files read back with the app's own readers.
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Browser, Page } from 'playwright-core';
import { expect } from 'vitest';
import type { Recipe } from '../../web/src/hair/recipe';
import { readHairstyle } from '../../web/src/io/formats';
import type { Hairstyle } from '../../web/src/io/hairstyle';
import { ARTIFACTS, decodePng, type Image, launchBrowser, luminance, newPage, waitForHairstyle } from './harness.mjs';

/**
 * A view counts as drawn when the luminance of its middle (the centre 60 % each way, clear of the
 * title, labels and stats line) varies by more than this (0..255 units, squared). The empty view,
 * one background colour, gives 0; the head with 1,500 strands about 1,800.
 */
export const MIN_VARIANCE = 100;
/** ... and when less than this fraction of the middle is the background colour. */
export const MAX_BACKGROUND = 0.95;

export type Rect = { x: number; y: number; width: number; height: number };

/**
 * The page path for a recipe: `?backend=...#seed=...` with the link fields in recipeToHash's order;
 * `style` and `model_id` only when given (a link without a style is one made before style priors).
 */
export function link(recipe: Partial<Recipe>, backend: string | null = 'wasm'): string {
  const r = { seed: 3, strands: 1500, curliness: 1, curl_seed: 0, temperature: 1, guides: 256, ...recipe };
  const hash = `#seed=${r.seed}&strands=${r.strands}&curliness=${r.curliness}&curl_seed=${r.curl_seed}`
    + `&temperature=${r.temperature}&guides=${r.guides}`
    + (r.style === undefined ? '' : `&style=${r.style}`) + (r.model_id === undefined ? '' : `&model=${r.model_id}`);
  return `/${backend === null ? '' : `?backend=${backend}`}${hash}`;
}

/**
 * Saves a screenshot of the page under ARTIFACTS and returns its pixels and where the view (the
 * canvas) is in it.
 */
export async function screenshot(page: Page, name: string): Promise<{ image: Image; view: Rect }> {
  mkdirSync(ARTIFACTS, { recursive: true });
  const png = await page.screenshot({ path: join(ARTIFACTS, `${name}.png`) });
  const box = await page.locator('#viewport canvas').boundingBox();
  if (box === null) throw new Error('The page has no visible #viewport canvas');
  const view = { x: Math.round(box.x), y: Math.round(box.y), width: Math.round(box.width), height: Math.round(box.height) };
  return { image: decodePng(png), view };
}

/** The middle 60 % of a rectangle each way. */
export function middle(rect: Rect): Rect {
  return {
    x: Math.round(rect.x + 0.2 * rect.width),
    y: Math.round(rect.y + 0.2 * rect.height),
    width: Math.round(0.6 * rect.width),
    height: Math.round(0.6 * rect.height),
  };
}

/** Asserts that the middle of `rect` shows something other than the background. */
export function expectDrawn(image: Image, rect: Rect, what: string): ReturnType<typeof luminance> {
  const stats = luminance(image, middle(rect));
  expect(stats.variance, `${what}: luminance variance ${stats.variance.toFixed(1)}`).toBeGreaterThan(MIN_VARIANCE);
  expect(stats.background, `${what}: background fraction ${stats.background.toFixed(3)}`).toBeLessThan(MAX_BACKGROUND);
  return stats;
}

/** Mean absolute difference per colour channel (0..255) of two screenshots in the middle of `rect`. */
export function pictureDifference(a: Image, b: Image, rect: Rect): number {
  expect([b.width, b.height, b.channels]).toEqual([a.width, a.height, a.channels]);
  const { x, y, width, height } = middle(rect);
  const colours = Math.min(a.channels, 3);
  let sum = 0;
  for (let row = y; row < y + height; row++) {
    for (let col = x; col < x + width; col++) {
      const i = (row * a.width + col) * a.channels;
      for (let k = 0; k < colours; k++) sum += Math.abs(a.data[i + k] - b.data[i + k]);
    }
  }
  return sum / (width * height * colours);
}

/** Saves a downloaded file under ARTIFACTS (for the Python reader, and for people). */
export function keep(name: string, bytes: Uint8Array): string {
  mkdirSync(ARTIFACTS, { recursive: true });
  const path = join(ARTIFACTS, name);
  writeFileSync(path, bytes);
  return path;
}

/** A file's hairstyle by the app's own (TypeScript) readers. */
export function parse(name: string, bytes: Uint8Array): Hairstyle {
  return readHairstyle(name, new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength));
}

/** The largest coordinate difference of two hairstyles of the same strands and points. */
export function maxDifference(a: Hairstyle, b: Hairstyle): number {
  expect(b.offsets).toEqual(a.offsets);
  let max = 0;
  for (let i = 0; i < a.points.length; i++) max = Math.max(max, Math.abs(a.points[i] - b.points[i]));
  return max;
}

/**
 * A browser and its page showing `recipe`'s hairstyle (a link, on WASM): where a test file starts.
 * `watch` sees the page before it navigates (to listen to its requests, say).
 */
export async function pageWith(origin: string, recipe: Partial<Recipe>, watch: (page: Page) => void = () => {}): Promise<{ browser: Browser; page: Page }> {
  const browser = await launchBrowser();
  const page = await newPage(browser);
  watch(page);
  await page.goto(origin + link(recipe));
  await waitForHairstyle(page, { strands: recipe.strands });
  return { browser, page };
}

/** The panel's controller labelled `name` exactly. */
export function controller(page: Page, name: string) {
  return page.locator('.lil-controller').filter({ has: page.locator('.lil-name', { hasText: new RegExp(`^${name}$`) }) });
}
