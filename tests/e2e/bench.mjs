// The web app's speed in headless chromium on WASM (`npm run bench`; `make bench-web` builds first):
//
//   - page load: navigation start to the first hairstyle drawn (the default page, 10,000 strands,
//     models downloaded from a local server, nothing cached);
//   - generation, stage by stage (window.__tress.timings), for 10,000 and 100,000 strands, each
//     the median of --runs hairstyles (different seeds) generated after the first;
//   - frame time: mean ms per frame with the hairstyle drawn (window.__tressFrameTime, which the
//     viewer sets: frames are drawn on demand, so the benchmark asks for them back to back), over
//     up to --frames frames, fewer when one frame is slow (about FRAME_BUDGET_MS in all).
//
//   node tests/e2e/bench.mjs [--runs 3] [--big-runs 1] [--frames 5] [--json out.json] [--build]
//
// Builds dist/ first when there is none (or with --build); otherwise benchmarks the build there.
// CHROMIUM overrides the browser path (/usr/bin/chromium).
import { spawnSync } from 'node:child_process';
import { existsSync, writeFileSync } from 'node:fs';
import { cpus } from 'node:os';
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
  ];
  return lines.join('\n');
}
