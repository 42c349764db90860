// A short seeded random-action run (tests/e2e/monkey.mjs, which also runs long ones from the
// command line): 60 actions of a visitor's on a machine without a WebGPU adapter leave no page
// error, no console error, every action answered and the page still drawing a link afterwards.
import type { Browser } from 'playwright-core';
import { afterAll, beforeAll, expect, inject, test } from 'vitest';
import { launchBrowser, settled, VIEWPORT } from './harness.mjs';
import { runMonkey, summary } from './monkey.mjs';

const origin = inject('origin');
const ACTIONS = 60;
const SEED = 19;

let browser: Browser;

beforeAll(async () => {
  browser = await launchBrowser({ webgpu: false });
});

afterAll(async () => {
  await browser?.close();
});

test(`${ACTIONS} seeded random actions: no page or console error, every action answered, the page still works`, async () => {
  const context = await browser.newContext({ viewport: VIEWPORT, acceptDownloads: true });
  const page = await context.newPage();
  await page.goto(`${origin}/?backend=wasm`);
  await settled(page);
  const report = await runMonkey(page, { origin, actions: ACTIONS, seed: SEED });
  const figures = summary(report);
  console.log(JSON.stringify(figures));
  expect(report.pageErrors).toEqual([]);
  expect(report.consoleErrors).toEqual([]);
  expect(report.actions.filter((a) => a.failed !== undefined)).toEqual([]);
  expect(report.finalDrawn).toBe(true);
  await context.close();
}, 900_000);
