// The page on a phone (issue 19, item 4): at 390 x 844 with touch, the view takes the width, the
// panel opens from its title bar and every control in it can be reached and clicked, the stats
// line stays one line, and one finger orbits while two pinch to zoom.
import type { Browser, CDPSession, Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, inject, test } from 'vitest';
import { launchBrowser, pageStatus, waitForHairstyle } from './harness.mjs';
import { expectDrawn, link, screenshot } from './support';

const origin = inject('origin');
const PHONE = { width: 390, height: 844 };

let browser: Browser;
let page: Page;
let touch: CDPSession;
const errors: string[] = [];

beforeAll(async () => {
  browser = await launchBrowser();
  page = await browser.newPage({ viewport: PHONE, hasTouch: true, isMobile: true, deviceScaleFactor: 1 });
  page.on('pageerror', (error) => errors.push(error.message));
  touch = await page.context().newCDPSession(page);
  await page.goto(origin + link({ seed: 3, strands: 1500, guides: 256 }));
  await waitForHairstyle(page, { strands: 1500 });
});

afterAll(async () => {
  await browser?.close();
});

type Point = { x: number; y: number };

/** Moves touch points from `from` to `to` (one entry a finger) in `steps` steps. */
async function swipe(from: Point[], to: Point[], steps = 10): Promise<void> {
  const at = (t: number) => from.map((p, i) => ({ x: p.x + t * (to[i].x - p.x), y: p.y + t * (to[i].y - p.y), id: i }));
  await touch.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(0) });
  for (let s = 1; s <= steps; s++) await touch.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(s / steps) });
  await touch.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
}

async function camera(): Promise<{ position: number[]; target: number[] }> {
  const state = (await pageStatus(page)).camera;
  if (state === null) throw new Error('The page publishes no camera');
  return state;
}

const distance = (c: { position: number[]; target: number[] }) => Math.hypot(...c.position.map((v, i) => v - c.target[i]));

describe('at 390 x 844 with touch', () => {
  test('the view takes the width and the panel starts as its title bar; the stats line is one line', async () => {
    const canvas = await page.locator('#viewport canvas').boundingBox();
    const panel = await page.locator('#panel').boundingBox();
    const stats = page.locator('#stats');
    const lineHeight = await stats.evaluate((e) => parseFloat(getComputedStyle(e).lineHeight));
    const statsBox = await stats.boundingBox();
    console.log(`phone: view ${canvas?.width} x ${canvas?.height} px of ${PHONE.width} x ${PHONE.height}; `
      + `closed panel ${panel?.width} x ${panel?.height} px; stats line ${statsBox?.height} px high`);
    expect(canvas!.width).toBeGreaterThanOrEqual(0.6 * PHONE.width);
    expect(panel!.height).toBeLessThan(60);
    expect(await page.locator('#panel .lil-gui.lil-root').getAttribute('class')).toMatch(/lil-closed/);
    expect(statsBox!.height).toBeLessThanOrEqual(1.5 * lineHeight);
    expect(statsBox!.x + statsBox!.width).toBeLessThanOrEqual(PHONE.width);
    expect(await page.locator('#viewport canvas').evaluate((e) => getComputedStyle(e).touchAction)).toBe('none');
    const { image, view } = await screenshot(page, 'phone-closed');
    expectDrawn(image, view, 'the phone view');
  });

  test('one finger orbits the camera and two pinch to zoom', async () => {
    const box = (await page.locator('#viewport canvas').boundingBox())!;
    const c = { x: box.x + box.width / 2, y: box.y + box.height / 2 };
    const before = await camera();
    await swipe([c], [{ x: c.x - 150, y: c.y }]);
    // A damped camera (before a slow frame turned damping off) glides there over frames.
    await expect.poll(async () => Math.hypot(...(await camera()).position.map((v, i) => v - before.position[i])),
      { timeout: 30_000 }).toBeGreaterThan(0.1);
    const orbited = await camera();
    await swipe([{ x: c.x - 40, y: c.y }, { x: c.x + 40, y: c.y }], [{ x: c.x - 140, y: c.y }, { x: c.x + 140, y: c.y }]);
    await expect.poll(async () => distance(await camera()), { timeout: 30_000 }).toBeLessThan(0.9 * distance(orbited));
    await page.keyboard.press('r');
  });

  test('the title bar opens the panel, and every control in it can be scrolled to and clicked', async () => {
    await page.locator('#panel .lil-gui.lil-root > .lil-title').click();
    // A page busy drawing (a loaded machine) may take a moment to run the click's handler.
    await expect.poll(async () => page.locator('#panel .lil-gui.lil-root').getAttribute('class'),
      { timeout: 10_000 }).not.toMatch(/lil-closed/);
    const controllers = page.locator('#panel .lil-controller');
    const count = await controllers.count();
    expect(count).toBeGreaterThan(20);
    const unreachable: string[] = [];
    for (let i = 0; i < count; i++) {
      const controller = controllers.nth(i);
      const name = (await controller.locator('.lil-name').textContent()) ?? `controller ${i}`;
      await controller.scrollIntoViewIfNeeded();
      const box = await controller.boundingBox();
      const inside = box !== null && box.x >= 0 && box.y >= 0 && box.x + box.width <= PHONE.width + 0.5
        && box.y + box.height <= PHONE.height + 0.5;
      // The control itself (a button, field, slider or select), not covered by anything.
      const widget = controller.locator('button, input, select, .lil-slider').first();
      const clickable = await widget.click({ trial: true, timeout: 2_000 }).then(() => true, () => false);
      if (!inside || !clickable) unreachable.push(`${name} (${inside ? 'covered' : 'off screen'})`);
    }
    console.log(`phone: ${count} controls in the open panel, ${count - unreachable.length} reachable`);
    expect(unreachable).toEqual([]);
    await page.locator('#panel .lil-gui.lil-root > .lil-title').scrollIntoViewIfNeeded();
    await screenshot(page, 'phone-open');
    expect(errors).toEqual([]);
  });
});
