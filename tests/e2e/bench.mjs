// The web app's speed in headless chromium on WASM (`npm run bench`; `make bench-web` builds first):
//
//   - page load: navigation start to the first hairstyle drawn (the default page, 10,000 strands,
//     models downloaded from a local server, nothing cached);
//   - generation, stage by stage (window.__tress.timings), for 10,000 and 100,000 strands, each
//     the median of --runs hairstyles (different seeds) generated after the first;
//   - frame time: mean ms per frame with the hairstyle drawn (window.__tressFrameTime, which the
//     viewer sets: frames are drawn on demand, so the benchmark asks for them back to back), over
//     up to --frames frames, fewer when one frame is slow (about FRAME_BUDGET_MS in all);
//   - start-up: the first paint, index.html's picture of the head (Element Timing) and the head
//     drawn by the page (window.__tress.headDrawn), on the first page's clock;
//   - saving the first hairstyle in each format: click to download, and the page's longest stall
//     meanwhile (the largest gap between ticks of a 5 ms timer; the file worker writes); then
//     opening the saved .obj: the file given to the page until it is drawn, and the longest stall.
//
//   node tests/e2e/bench.mjs [--runs 3] [--big-runs 1] [--frames 5] [--json out.json] [--build]
//
// Builds dist/ first when there is none (or with --build); otherwise benchmarks the build there.
// CHROMIUM overrides the browser path (/usr/bin/chromium).
import { spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdtempSync, statSync, writeFileSync } from 'node:fs';
import { cpus, tmpdir } from 'node:os';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { launchBrowser, newPage, pageStatus, startPreview, waitForHairstyle } from './harness.mjs';

const { values: options } = parseArgs({
  options: {
    runs: { type: 'string', default: '3' },
    'big-runs': { type: 'string', default: '1' },
    frames: { type: 'string', default: '5' },
    json: { type: 'string' },
    build: { type: 'boolean', default: false },
  },
});
const SIZES = [
  { strands: 10_000, runs: Number(options.runs) },
  { strands: 100_000, runs: Number(options['big-runs']) },
];
const FRAMES = Number(options.frames);
const FRAME_BUDGET_MS = 20_000;

if (options.build || !existsSync('dist/index.html')) {
  console.error(options.build ? 'Building dist/ (--build)' : 'dist/ has no build: building it first');
  const built = spawnSync('npm', ['run', 'build'], { stdio: 'inherit' });
  if (built.status !== 0) process.exit(built.status ?? 1);
} else {
  console.error('Benchmarking the build in dist/ (--build rebuilds it first)');
}

const server = await startPreview({ quiet: true });
const browser = await launchBrowser();
/** @type {Record<string, any>} */
const results = { browser: `chromium ${browser.version()}`, cpus: cpus().length, cpu: cpus()[0]?.model ?? '' };
try {
  const page = await newPage(browser, () => {});
  // The moment the page first says 'ready', on the page's own clock (0 = navigation start).
  await page.addInitScript(() => {
    const observer = new MutationObserver(() => {
      if (document.body?.dataset.state === 'ready') {
        /** @type {any} */ (window).__firstReady = performance.now();
        observer.disconnect();
      }
    });
    observer.observe(document, { subtree: true, attributes: true, attributeFilter: ['data-state'] });
  });
  await page.goto(`${server.origin}/?backend=wasm`);
  const first = await waitForHairstyle(page, { strands: 10_000 });
  results.threads = /WASM, (\d+) thread/.exec(first.stats)?.[1] ?? '?';
  results.loadMs = await page.evaluate(() => /** @type {any} */ (window).__firstReady);
  progress(`page load to the first hairstyle: ${seconds(results.loadMs)}`);
  results.startup = await startup(page);
  progress(`first paint ${seconds(results.startup.paintMs)}, head picture ${seconds(results.startup.pictureMs)}, head drawn ${seconds(results.startup.headMs)}`);
  results.saves = [];
  /** @type {string} */
  let obj = '';
  for (const format of ['.hair', '.data', '.obj', '.ply', '.usda']) {
    const saved = await save(page, format);
    if (format === '.obj') obj = saved.path;
    results.saves.push({ format, ms: saved.ms, stallMs: saved.stallMs, bytes: saved.bytes });
    progress(`save ${format} (${megabytes(saved.bytes)}): ${seconds(saved.ms)}, longest stall ${seconds(saved.stallMs)}`);
  }
  results.open = await open(page, obj);
  progress(`open .obj: ${seconds(results.open.ms)}, longest stall ${seconds(results.open.stallMs)}`);

  // The first hairstyle's stages: cold (each graph's first run makes its session).
  results.sizes = [{ strands: 10_000, runs: 1, first: true, timings: first.timings, frameMs: null, frames: 0 }];
  let seed = 100;
  for (const { strands, runs } of SIZES) {
    /** @type {Record<string, number>[]} */
    const timings = [];
    for (let run = 0; run < runs; run++) {
      seed++;
      const hash = `#seed=${seed}&strands=${strands}&curliness=1&curl_seed=0&temperature=1&guides=512`;
      await page.evaluate((h) => { location.hash = h; }, hash);
      const status = await waitForHairstyle(page, { strands, recipe: { seed } });
      timings.push(status.timings);
      progress(`${strands.toLocaleString('en-US')} strands, run ${run + 1}/${runs}: total ${seconds(status.timings.total)}`);
    }
    // One frame first, to see how many fit the budget.
    let frames = 1;
    let frameMs = await frameTime(page, 1);
    const affordable = Math.min(FRAMES, Math.floor(FRAME_BUDGET_MS / frameMs));
    if (affordable > 1) {
      frames = affordable;
      frameMs = await frameTime(page, frames);
    }
    progress(`${strands.toLocaleString('en-US')} strands: ${frameMs.toFixed(0)} ms a frame (${frames})`);
    const view = await page.locator('#viewport canvas').boundingBox();
    results.view = view === null ? '' : `${Math.round(view.width)}×${Math.round(view.height)}`;
    results.sizes.push({ strands, runs, timings: medians(timings), frameMs, frames, points: (await pageStatus(page)).points });
  }
} finally {
  await browser.close();
  await server.stop();
}

if (options.json !== undefined) writeFileSync(options.json, `${JSON.stringify(results, null, 2)}\n`);
console.log(table(results));

/**
 * Mean ms per frame over `frames` frames drawn back to back.
 *
 * @param {import('playwright-core').Page} page
 * @param {number} frames
 */
async function frameTime(page, frames) {
  return page.evaluate((n) => {
    if (window.__tressFrameTime === undefined) throw new Error('The page has no window.__tressFrameTime (an old build?)');
    return window.__tressFrameTime(n);
  }, frames);
}

/**
 * When the first page painted, showed the head's picture and drew the head (ms after navigation).
 *
 * @param {import('playwright-core').Page} page
 */
async function startup(page) {
  return page.evaluate(() => new Promise((resolve) => {
    const paint = performance.getEntriesByName('first-contentful-paint')[0]?.startTime ?? NaN;
    const headMs = window.__tress.headDrawn ?? NaN;
    const done = (/** @type {number} */ pictureMs) => resolve({ paintMs: paint, pictureMs, headMs });
    new PerformanceObserver((list) => {
      for (const entry of /** @type {any[]} */ (list.getEntries())) {
        if (entry.identifier === 'head-picture') done(entry.renderTime || entry.loadTime);
      }
    }).observe({ type: 'element', buffered: true });
    setTimeout(() => done(NaN), 2_000);
  }));
}

/**
 * Saves the hairstyle on screen in `format`: ms from the click to the download, and the longest
 * the page's thread was held meanwhile.
 *
 * @param {import('playwright-core').Page} page
 * @param {string} format
 */
async function save(page, format) {
  await watchStalls(page);
  const [download] = await Promise.all([
    page.waitForEvent('download', { timeout: 120_000 }),
    page.locator('.lil-controller.lil-function button', { hasText: `save ${format}` }).click(),
  ]);
  const path = await download.path();
  return { ...await stalls(page), path, bytes: statSync(path).size };
}

/**
 * Opens a file in the page: ms from giving it until it is drawn, and the longest stall meanwhile.
 *
 * @param {import('playwright-core').Page} page
 * @param {string} path
 */
async function open(page, path) {
  // Given by path, as a visitor's picker gives it: playwright passes a buffer through the page's own thread.
  const file = join(mkdtempSync(join(tmpdir(), 'tress-bench-')), 'saved.obj');
  copyFileSync(path, file);
  await watchStalls(page);
  await page.setInputFiles('input[type=file]', file);
  await waitForHairstyle(page, { recipe: null }, 300_000);
  return stalls(page);
}

/**
 * Starts timing the page's thread: a 5 ms timer whose largest gap between ticks is the longest stall.
 *
 * @param {import('playwright-core').Page} page
 */
async function watchStalls(page) {
  await page.evaluate(() => {
    const watch = { last: performance.now(), stall: 0, start: performance.now() };
    /** @type {any} */ (window).__stallWatch = watch;
    /** @type {any} */ (window).__stallTimer = setInterval(() => {
      const now = performance.now();
      watch.stall = Math.max(watch.stall, now - watch.last);
      watch.last = now;
    }, 5);
  });
}

/**
 * Stops watchStalls' timer: ms since it started and the longest stall.
 *
 * @param {import('playwright-core').Page} page
 * @returns {Promise<{ ms: number, stallMs: number }>}
 */
async function stalls(page) {
  return page.evaluate(() => {
    const w = /** @type {any} */ (window);
    clearInterval(w.__stallTimer);
    const now = performance.now();
    return { ms: now - w.__stallWatch.start, stallMs: Math.max(w.__stallWatch.stall, now - w.__stallWatch.last) };
  });
}

/** @param {number} bytes */
function megabytes(bytes) {
  return `${(bytes / 1e6).toFixed(1)} MB`;
}

/** @param {string} line */
function progress(line) {
  console.error(`  ${line}`);
}

/** @param {number} ms */
function seconds(ms) {
  return ms >= 1000 ? `${(ms / 1000).toFixed(2)} s` : `${Math.round(ms)} ms`;
}

/**
 * Stage by stage medians, stages in the order the first run lists them.
 *
 * @param {Record<string, number>[]} runs
 */
function medians(runs) {
  /** @type {Record<string, number>} */
  const out = {};
  for (const stage of Object.keys(runs[0] ?? {})) {
    const values = runs.map((r) => r[stage]).filter((v) => v !== undefined).sort((a, b) => a - b);
    const mid = values.length >> 1;
    out[stage] = values.length % 2 === 1 ? values[mid] : (values[mid - 1] + values[mid]) / 2;
  }
  return out;
}

/** A markdown table of the results. @param {Record<string, any>} r */
function table(r) {
  /** @type {{ strands: number, runs: number, first?: boolean, timings: Record<string, number>, frameMs: number | null, frames: number }[]} */
  const sizes = r.sizes;
  const stages = [...new Set(sizes.flatMap((s) => Object.keys(s.timings)))].filter((s) => s !== 'total');
  const head = ['', ...sizes.map((s) => `${s.strands.toLocaleString('en-US')} strands${s.first ? ', first (cold)' : ''}`)];
  /** @type {string[][]} */
  const rows = [
    ['page load → first hairstyle drawn', seconds(r.loadMs), ...sizes.slice(1).map(() => '')],
    ...stages.map((stage) => [`generation: ${stage}`, ...sizes.map((s) => (s.timings[stage] === undefined ? '' : seconds(s.timings[stage])))]),
    ['generation: total (request → drawable)', ...sizes.map((s) => seconds(s.timings.total))],
    [`frame time (${r.view} view)`, ...sizes.map((s) => (s.frameMs === null ? '' : `${seconds(s.frameMs)} (${s.frames})`))],
  ];
  const later = sizes.filter((s) => !s.first);
  const lines = [
    `Tress web app, ${r.browser} headless (SwiftShader GL), WASM ${r.threads} threads, ${r.cpus} CPUs (${r.cpu})`,
    'first (cold): the default page\'s hairstyle; then the median of '
      + `${later.map((s) => `${s.runs} at ${s.strands.toLocaleString('en-US')}`).join(', ')} strands; `
      + 'frame time: the mean over (n) frames',
    '',
    `| ${head.join(' | ')} |`,
    `|${head.map((_, i) => (i === 0 ? ':---' : '---:')).join('|')}|`,
    ...rows.map((row) => `| ${row.join(' | ')} |`),
    '',
    `Start-up: first paint ${seconds(r.startup.paintMs)}, the head's picture ${seconds(r.startup.pictureMs)}, `
      + `the head drawn ${seconds(r.startup.headMs)} after navigation.`,
    '',
    '| the first hairstyle (10,000 strands) | size | click → done | longest stall of the page |',
    '|:---|---:|---:|---:|',
    .../** @type {{ format: string, ms: number, stallMs: number, bytes: number }[]} */ (r.saves)
      .map((f) => `| save ${f.format} | ${megabytes(f.bytes)} | ${seconds(f.ms)} | ${seconds(f.stallMs)} |`),
    `| open the saved .obj | | ${seconds(r.open.ms)} | ${seconds(r.open.stallMs)} |`,
  ];
  return lines.join('\n');
}
