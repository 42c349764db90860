// WebGPU against WASM, and the fallback to WASM. Chromium with --enable-unsafe-webgpu offers
// SwiftShader's WebGPU adapter (a fallback adapter: the CPU), which `?backend=webgpu` uses and
// 'auto' leaves alone; without the flag chromium has navigator.gpu but no adapter. SwiftShader's
// WebGPU is slow (20 to 80 s for 150 strands and 64 guides on the loaded 2-core machine, against
// 1 to 3 s on WASM), hence the tiny recipe.
import type { Browser, Page } from 'playwright-core';
import { afterAll, describe, expect, inject, test } from 'vitest';
import { download, launchBrowser, newPage, waitForHairstyle } from './harness.mjs';
import { expectDrawn, keep, link, maxDifference, parse, screenshot } from './support';

const origin = inject('origin');
const TINY = { seed: 5, strands: 150, guides: 64, curliness: 1 };
/** Metres: float32 kernels on two backends, summed in different orders; no point further apart.
 * The graphs' outputs agree to ~1e-5 m; the keep-out stage re-routes strands that dive into the
 * head along it and magnifies their differences (docs/generation.md "Keep-out"), by how much
 * depends on where a strand walks: 0.9 mm at worst with the model before the guide blend (13 of
 * the 150 strands 0.05 to 0.9 mm apart), 6.2 mm on one strand with it (7 strands over 0.1 mm). */
const AGREEMENT = 1e-2;
/** Metres: 90 % of the points are this close, which keep-out's few re-routed strands leave alone
 * (the 90th percentile is 1.3e-6 m to 4.8e-7 m, the 99th 0.45 to 0.51 mm). */
const TYPICAL = 5e-5;

const browsers: Browser[] = [];
afterAll(async () => {
  for (const browser of browsers) await browser.close();
});

async function browser(webgpu: boolean): Promise<Browser> {
  const launched = await launchBrowser({ webgpu });
  browsers.push(launched);
  return launched;
}

/** Opens `path`, waits for its hairstyle and returns the page, its status and its .hair. */
async function generate(on: Browser, path: string, name: string) {
  const page: Page = await newPage(on, () => {});
  await page.goto(origin + path);
  const status = await waitForHairstyle(page, { strands: TINY.strands });
  const file = await download(page, 'save .hair');
  keep(`${name}.hair`, file.bytes);
  const { image, view } = await screenshot(page, name);
  expectDrawn(image, view, name);
  await page.close();
  return { status, hairstyle: parse(file.name, file.bytes) };
}

/** Per point, the distance between two point arrays (xyz interleaved). */
function pointDistances(a: Float32Array, b: Float32Array): Float64Array {
  const out = new Float64Array(a.length / 3);
  for (let i = 0; i < out.length; i++) {
    out[i] = Math.hypot(a[3 * i] - b[3 * i], a[3 * i + 1] - b[3 * i + 1], a[3 * i + 2] - b[3 * i + 2]);
  }
  return out;
}

describe('backends', () => {
  let withAdapter: Browser;
  let without: Browser;

  test('WebGPU (SwiftShader) and WASM draw the same hairstyle within 1 cm, 90 % of points within 0.05 mm', async () => {
    withAdapter = await browser(true);
    const gpu = await generate(withAdapter, link(TINY, 'webgpu'), 'backend-webgpu');
    expect(gpu.status.backend).toBe('webgpu');
    expect(gpu.status.stats).toMatch(/ · WebGPU( \([^)]*\))? · /);
    const wasm = await generate(withAdapter, link(TINY, 'wasm'), 'backend-wasm');
    expect(wasm.status.backend).toBe('wasm');
    expect(wasm.status.recipe).toEqual(gpu.status.recipe);
    const difference = maxDifference(gpu.hairstyle, wasm.hairstyle);
    const distances = pointDistances(gpu.hairstyle.points, wasm.hairstyle.points).sort();
    const p90 = distances[Math.floor(0.9 * (distances.length - 1))];
    const p99 = distances[Math.floor(0.99 * (distances.length - 1))];
    console.log(`WebGPU vs WASM, ${TINY.strands} strands: largest coordinate difference ${(difference * 1e3).toFixed(4)} mm, `
      + `90th / 99th percentile point distance ${(p90 * 1e3).toFixed(5)} / ${(p99 * 1e3).toFixed(5)} mm; `
      + `generation ${gpu.status.timings.total.toFixed(0)} ms against ${wasm.status.timings.total.toFixed(0)} ms`);
    expect(difference).toBeLessThan(AGREEMENT);
    expect(p90).toBeLessThan(TYPICAL);
  }, 400_000);

  test('with only a fallback adapter, the page picks WASM', async () => {
    withAdapter ??= await browser(true);
    const { status } = await generate(withAdapter, link(TINY, null), 'auto-fallback-adapter');
    expect(status.backend).toBe('wasm');
    expect(status.stats).toMatch(/ · WASM, \d+ threads?( \+ \d+ strand lanes)? · /);
  });

  test('with no adapter at all, the page falls back to WASM and says so', async () => {
    without = await browser(false);
    const probe = await newPage(without, () => {});
    // Any page of the origin (not the app, which would start generating); the app's worker asks
    // for the adapter, so ask the same way, from a worker.
    await probe.goto(`${origin}/models/manifest.json`);
    const adapter = await probe.evaluate(async () => {
      const code = 'onmessage = async () => postMessage(navigator.gpu === undefined ? "none" '
        + ': String(await navigator.gpu.requestAdapter()));';
      const worker = new Worker(URL.createObjectURL(new Blob([code], { type: 'text/javascript' })));
      return new Promise<string>((resolve) => {
        worker.onmessage = (event) => resolve(String(event.data));
        worker.postMessage(0);
      });
    });
    expect(['none', 'null']).toContain(adapter);
    await probe.close();
    const { status } = await generate(without, link(TINY, null), 'auto-no-adapter');
    expect(status.backend).toBe('wasm');
    expect(status.error).toBeNull();
    expect(status.stats).toMatch(/ · WASM, \d+ threads?( \+ \d+ strand lanes)? · /);
  });

  test('with no adapter, ?backend=webgpu runs on WASM, draws, and says why', async () => {
    without ??= await browser(false);
    const { status } = await generate(without, link(TINY, 'webgpu'), 'webgpu-no-adapter');
    expect(status.backend).toBe('wasm');
    expect(status.error).toBeNull();
    // The line's text ends with its dismiss button's ×.
    expect(status.notice).toMatch(/^WebGPU could not start here \(no adapter\): running on WASM instead×?$/);
    expect(status.stats).toMatch(/ · WASM, \d+ threads?( \+ \d+ strand lanes)? · /);
  });
});
