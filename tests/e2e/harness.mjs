// What the screenshot script, the benchmark and the end-to-end tests share: serving the built app
// (dist/) with `vite preview`, launching Debian's chromium with software GL (and WebGPU), waiting
// on the page's state, saving its files, and reading PNG screenshots back into pixels.
//
// Plain JavaScript so that `node tests/e2e/*.mjs` runs it without a build step; the types are in
// JSDoc (tests/e2e/tsconfig.json checks them).
import { spawn } from 'node:child_process';
import { existsSync } from 'node:fs';
import { readFile } from 'node:fs/promises';
import { createServer } from 'node:net';
import { inflateSync } from 'node:zlib';
import { chromium } from 'playwright-core';

/** @typedef {import('playwright-core').Browser} Browser */
/** @typedef {import('playwright-core').Page} Page */
/** @typedef {import('../../web/src/hair/recipe').Recipe} Recipe */

/** The browser: CHROMIUM overrides Debian's package path. */
export const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
/** Software GL: these run on machines without a GPU. */
export const SOFTWARE_GL = ['--use-angle=swiftshader', '--enable-unsafe-swiftshader'];
/** Lets chromium offer SwiftShader's WebGPU adapter (a fallback adapter) on Linux. */
export const UNSAFE_WEBGPU = '--enable-unsafe-webgpu';
/** Where the e2e tests leave their screenshots and files, for people to look at (in .gitignore). */
export const ARTIFACTS = 'test-artifacts/e2e';
/** The page size every script uses, so screenshots and frame times compare. */
export const VIEWPORT = { width: 1280, height: 800 };

/** A port nobody listens on now (the OS picks it). */
export async function freePort() {
  return new Promise((resolve, reject) => {
    const server = createServer();
    server.unref();
    server.on('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const address = server.address();
      const port = typeof address === 'object' && address !== null ? address.port : 0;
      server.close(() => resolve(port));
    });
  });
}

/**
 * Serves dist/ with `vite preview` (COOP/COEP from vite.config.ts) and waits until it answers.
 *
 * @param {{ port?: number, quiet?: boolean }} [options] port: default a free one; quiet: drop the
 *   server's own output.
 * @returns {Promise<{ origin: string, stop: () => Promise<void> }>}
 */
export async function startPreview({ port, quiet = false } = {}) {
  if (!existsSync('dist/index.html')) throw new Error('dist/ has no build: run `npm run build` first');
  const chosen = port ?? await freePort();
  // vite's own script, not npx, so that killing the child stops the server. --bypass-lock: vite
  // refuses a second preview of the project, but each script and test run wants its own (a port each).
  const server = spawn(process.execPath,
    ['node_modules/vite/bin/vite.js', 'preview', '--port', String(chosen), '--strictPort', '--host', '127.0.0.1', '--bypass-lock'],
    { stdio: quiet ? 'ignore' : ['ignore', 'inherit', 'inherit'] });
  const exited = new Promise((resolve) => server.once('exit', resolve));
  const stop = async () => {
    if (server.exitCode === null && server.signalCode === null) server.kill();
    await exited;
  };
  const origin = `http://127.0.0.1:${chosen}`;
  try {
    await waitForServer(origin, 30_000, exited);
  } catch (error) {
    await stop();
    throw error;
  }
  return { origin, stop };
}

/**
 * @param {string} url
 * @param {number} ms
 * @param {Promise<unknown>} exited
 */
async function waitForServer(url, ms, exited) {
  let gone = false;
  void exited.then(() => { gone = true; });
  const deadline = Date.now() + ms;
  for (;;) {
    if (gone) throw new Error(`vite preview exited before answering at ${url}`);
    try {
      if ((await fetch(url)).ok) return;
    } catch {
      // not listening yet
    }
    if (Date.now() > deadline) throw new Error(`vite preview did not answer at ${url} within ${ms / 1000} s`);
    await new Promise((resolve) => setTimeout(resolve, 250));
  }
}

/**
 * Headless chromium with software GL.
 *
 * @param {{ webgpu?: boolean }} [options] webgpu: offer SwiftShader's WebGPU adapter (default
 *   true); without it the page has no adapter at all.
 * @returns {Promise<Browser>}
 */
export async function launchBrowser({ webgpu = true } = {}) {
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: webgpu ? [...SOFTWARE_GL, UNSAFE_WEBGPU] : SOFTWARE_GL,
  });
}

/**
 * A new page of `VIEWPORT` size whose console, errors and failed requests go to `log`.
 *
 * @param {Browser} browser
 * @param {(line: string) => void} [log]
 * @returns {Promise<Page>}
 */
export async function newPage(browser, log = console.log) {
  const page = await browser.newPage({ viewport: VIEWPORT, acceptDownloads: true });
  page.on('console', (message) => log(`[page ${message.type()}] ${message.text()}`));
  page.on('pageerror', (error) => log(`[page error] ${error.message}`));
  page.on('response', (response) => {
    if (response.status() >= 400) log(`[page http ${response.status()}] ${response.url()}`);
  });
  return page;
}

/**
 * Waits for the page to finish what it is doing: drawn ('ready') or failed ('error').
 *
 * Every request and every generated hairstyle moves the state off 'ready' at once, so call this
 * only after something that does (a navigation, a slider); to wait for a particular hairstyle use
 * `waitForHairstyle`.
 *
 * @param {Page} page
 * @param {number} [timeout] ms
 */
export async function settled(page, timeout = 600_000) {
  await page.waitForFunction(() => ['ready', 'error'].includes(document.body.dataset.state ?? ''), null, {
    timeout, polling: 250,
  });
}

/**
 * Waits until the page is ready with a hairstyle whose status matches `expected`: `strands`,
 * `points` or `backend` equal, `recipe` fields equal (`recipe: null` for an opened file). Throws
 * with the page's status and error line when the page ends in 'error' first.
 *
 * @param {Page} page
 * @param {{ strands?: number, points?: number, backend?: string, recipe?: Partial<Recipe> | null }} expected
 * @param {number} [timeout] ms
 */
export async function waitForHairstyle(page, expected, timeout = 600_000) {
  await page.waitForFunction((want) => {
    const s = window.__tress;
    if (document.body.dataset.state === 'error') return true;
    if (document.body.dataset.state !== 'ready') return false;
    for (const key of /** @type {const} */ (['strands', 'points', 'backend'])) {
      if (want[key] !== undefined && s[key] !== want[key]) return false;
    }
    if (want.recipe === null) return s.recipe === null;
    if (want.recipe !== undefined) {
      const recipe = s.recipe;
      if (recipe === null) return false;
      return Object.entries(want.recipe).every(([k, v]) => recipe[/** @type {keyof Recipe} */ (k)] === v);
    }
    return true;
  }, expected, { timeout, polling: 250 });
  const status = await pageStatus(page);
  if (status.state === 'error') {
    throw new Error(`The page failed instead of drawing ${JSON.stringify(expected)}: ${status.error}`);
  }
  return status;
}

/**
 * window.__tress with the error and notice lines (null while hidden), the stats line and the hash.
 *
 * @param {Page} page
 */
export async function pageStatus(page) {
  return page.evaluate(() => {
    const line = (/** @type {string} */ id) => {
      const element = document.getElementById(id);
      return element === null || element.hidden ? null : (element.textContent ?? '');
    };
    return {
      ...window.__tress,
      error: line('error'),
      notice: line('notice'),
      stats: document.getElementById('stats')?.textContent ?? '',
      hash: location.hash,
      isolated: window.crossOriginIsolated,
    };
  });
}

/**
 * Clicks a button of the panel's "files" folder (e.g. 'save .hair') and returns the download:
 * its suggested name and bytes, also saved under `saveAs` when given.
 *
 * @param {Page} page
 * @param {string} button the button's label
 * @param {string} [saveAs] a path for the file
 * @returns {Promise<{ name: string, bytes: Buffer }>}
 */
export async function download(page, button, saveAs) {
  const [file] = await Promise.all([
    page.waitForEvent('download', { timeout: 60_000 }),
    page.locator('.lil-controller.lil-function button', { hasText: button }).click(),
  ]);
  if (saveAs !== undefined) await file.saveAs(saveAs);
  return { name: file.suggestedFilename(), bytes: await readFile(saveAs ?? await file.path()) };
}

/**
 * Resolves after the page has drawn two more animation frames, so a view change is on screen.
 *
 * @param {Page} page
 */
export async function nextFrames(page) {
  await page.evaluate(() => new Promise((resolve) => {
    requestAnimationFrame(() => requestAnimationFrame(() => resolve(undefined)));
  }));
}

// ---------------------------------------------------------------------------------------- PNG
/**
 * @typedef {{ width: number, height: number, channels: number, data: Uint8Array }} Image
 * 8 bits per channel, rows top to bottom, `channels` bytes a pixel (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA).
 */

const PNG_SIGNATURE = Buffer.from([137, 80, 78, 71, 13, 10, 26, 10]);
const CHANNELS = new Map([[0, 1], [2, 3], [4, 2], [6, 4]]);

/**
 * Decodes an 8-bit, non-interlaced PNG (what chromium's screenshots are) with node:zlib.
 *
 * @param {Uint8Array} png
 * @returns {Image}
 */
export function decodePng(png) {
  const bytes = Buffer.from(png.buffer, png.byteOffset, png.byteLength);
  if (bytes.length < 8 || !bytes.subarray(0, 8).equals(PNG_SIGNATURE)) throw new Error('Not a PNG file');
  let width = 0;
  let height = 0;
  let channels = 0;
  /** @type {Buffer[]} */
  const idat = [];
  for (let at = 8; at + 8 <= bytes.length;) {
    const length = bytes.readUInt32BE(at);
    const type = bytes.toString('latin1', at + 4, at + 8);
    const body = bytes.subarray(at + 8, at + 8 + length);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      const [depth, colour, , , interlace] = body.subarray(8, 13);
      channels = CHANNELS.get(colour) ?? 0;
      if (depth !== 8 || channels === 0 || interlace !== 0) {
        throw new Error(`Unsupported PNG: bit depth ${depth}, colour type ${colour}, interlace ${interlace}`);
      }
    } else if (type === 'IDAT') {
      idat.push(body);
    } else if (type === 'IEND') {
      break;
    }
    at += 12 + length;
  }
  if (channels === 0) throw new Error('PNG without an IHDR chunk');
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  if (raw.length < height * (stride + 1)) throw new Error(`PNG data too short: ${raw.length} bytes`);
  const data = new Uint8Array(height * stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const out = y * stride;
    const up = out - stride;
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? data[out + x - channels] : 0;
      const b = y > 0 ? data[up + x] : 0;
      const c = x >= channels && y > 0 ? data[up + x - channels] : 0;
      let predictor;
      switch (filter) {
        case 0: predictor = 0; break;
        case 1: predictor = a; break;
        case 2: predictor = b; break;
        case 3: predictor = (a + b) >> 1; break;
        case 4: {
          const p = a + b - c;
          const pa = Math.abs(p - a);
          const pb = Math.abs(p - b);
          const pc = Math.abs(p - c);
          predictor = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
          break;
        }
        default: throw new Error(`PNG row ${y} has filter type ${filter}`);
      }
      data[out + x] = (line[x] + predictor) & 0xff;
    }
  }
  return { width, height, channels, data };
}

/**
 * Luminance statistics of a rectangle of an image (default the whole image), in 0..255 units.
 * `background`: the fraction of pixels within 8 of the corner pixel's luminance.
 *
 * @param {Image} image
 * @param {{ x: number, y: number, width: number, height: number }} [rect]
 */
export function luminance(image, rect = { x: 0, y: 0, width: image.width, height: image.height }) {
  const { channels, data } = image;
  /** @param {number} x @param {number} y */
  const at = (x, y) => {
    const i = (y * image.width + x) * channels;
    return channels < 3 ? data[i] : 0.2126 * data[i] + 0.7152 * data[i + 1] + 0.0722 * data[i + 2];
  };
  const corner = at(rect.x, rect.y);
  let sum = 0;
  let squares = 0;
  let near = 0;
  const n = rect.width * rect.height;
  for (let y = rect.y; y < rect.y + rect.height; y++) {
    for (let x = rect.x; x < rect.x + rect.width; x++) {
      const v = at(x, y);
      sum += v;
      squares += v * v;
      if (Math.abs(v - corner) <= 8) near++;
    }
  }
  const mean = sum / n;
  return { mean, variance: squares / n - mean * mean, background: near / n };
}

/**
 * Mean absolute difference per channel of two same-sized rectangles (0..255).
 *
 * @param {Image} image
 * @param {{ x: number, y: number, width: number, height: number }} a
 * @param {{ x: number, y: number }} b the other rectangle's corner
 */
export function meanDifference(image, a, b) {
  const { channels, data } = image;
  let sum = 0;
  for (let y = 0; y < a.height; y++) {
    for (let x = 0; x < a.width; x++) {
      const i = ((a.y + y) * image.width + a.x + x) * channels;
      const j = ((b.y + y) * image.width + b.x + x) * channels;
      for (let k = 0; k < Math.min(channels, 3); k++) sum += Math.abs(data[i + k] - data[j + k]);
    }
  }
  return sum / (a.width * a.height * Math.min(channels, 3));
}
