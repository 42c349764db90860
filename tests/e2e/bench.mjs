// The web app's speed in headless chromium on WASM (`npm run bench`; `make bench-web` builds first):
//
//   - page load: navigation start to the first guides on screen (the progressive display) and to
//     the first hairstyle drawn (the default page, 10,000 strands, models downloaded from a local
//     server, nothing cached), and the same on a second visit (the browser's caches warm);
//   - interaction on screen (request to the first frame showing the answer done on the GPU, and
//     to the whole picture): a new seed, a curliness move (the slider's input event) and a curl
//     re-roll (the button), at 10,000 and 100,000 strands;
//   - native onnxruntime (`tress generate`'s generator in .venv's Python) on the same recipes in
//     the same run, after the browser has closed: the same recipes' stages, and its compose + keep-out,
//     what a curliness move costs there, so each figure has a ratio that does not depend on the
//     machine or its load;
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
//   node tests/e2e/bench.mjs [--runs 3] [--big-runs 1] [--moves 3] [--frames 5] [--no-files] [--json out.json] [--build]
//
// Builds dist/ first when there is none (or with --build); otherwise benchmarks the build there.
// CHROMIUM overrides the browser path (/usr/bin/chromium).
import { spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdtempSync, statSync, writeFileSync } from 'node:fs';
import { cpus, loadavg, tmpdir } from 'node:os';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { launchBrowser, newPage, pageStatus, startPreview, waitForHairstyle } from './harness.mjs';

const { values: options } = parseArgs({
  options: {
    runs: { type: 'string', default: '3' },
    'big-runs': { type: 'string', default: '1' },
    frames: { type: 'string', default: '5' },
    moves: { type: 'string', default: '3' },
    'no-files': { type: 'boolean', default: false },
    json: { type: 'string' },
    build: { type: 'boolean', default: false },
  },
});
const SIZES = [
  { strands: 10_000, runs: Number(options.runs) },
  { strands: 100_000, runs: Number(options['big-runs']) },
];
const FRAMES = Number(options.frames);
const MOVES = Number(options.moves);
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
const results = { browser: `chromium ${browser.version()}`, cpus: cpus().length, cpu: cpus()[0]?.model ?? '', load: loadavg() };
try {
  const page = await newPage(browser, () => {});
  // The moments the page first and last said 'ready', on the page's own clock (0 = navigation start).
  await page.addInitScript(() => {
    const observer = new MutationObserver(() => {
      if (document.body?.dataset.state === 'ready') {
        const w = /** @type {any} */ (window);
        w.__firstReady ??= performance.now();
        w.__lastReady = performance.now();
      }
    });
    observer.observe(document, { subtree: true, attributes: true, attributeFilter: ['data-state'] });
  });
  const first = await visit(page);
  results.threads = /WASM, (\d+) thread/.exec(first.status.stats)?.[1] ?? '?';
  results.loadMs = first.readyMs;
  results.guidesMs = first.guidesMs;
  progress(`page load: first guides on screen ${seconds(first.guidesMs)}, first hairstyle ${seconds(first.readyMs)}`);
  results.startup = await startup(page);
  progress(`first paint ${seconds(results.startup.paintMs)}, head picture ${seconds(results.startup.pictureMs)}, head drawn ${seconds(results.startup.headMs)}`);
  results.saves = [];
  if (!options['no-files']) {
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
  }

  // The first hairstyle's stages: cold (each graph's first run makes its session).
  results.sizes = [{ strands: 10_000, runs: 1, first: true, timings: first.status.timings, frameMs: null, frames: 0 }];
  let seed = 100;
  results.interaction = [];
  for (const { strands, runs } of SIZES) {
    /** @type {Record<string, number>[]} */
    const timings = [];
    /** @type {{ shownMs: number, readyMs: number }[]} */
    const seeds = [];
    /** @type {number[]} */
    const seedList = [];
    for (let run = 0; run < runs; run++) {
      seed++;
      const hash = `#seed=${seed}&strands=${strands}&curliness=1&curl_seed=0&temperature=1&guides=512`;
      const asked = await page.evaluate((h) => { location.hash = h; return performance.now(); }, hash);
      const status = await waitForHairstyle(page, { strands, recipe: { seed } });
      timings.push(status.timings);
      seedList.push(seed);
      seeds.push(await onScreen(page, asked));
      progress(`${strands.toLocaleString('en-US')} strands, run ${run + 1}/${runs}: total ${seconds(status.timings.total)}, `
        + `on screen ${seconds(seeds[run].shownMs)}, whole ${seconds(seeds[run].readyMs)}`);
    }
    /** @type {{ shownMs: number, readyMs: number, workerMs: number, meshMs: number }[]} */
    const moves = [];
    for (let move = 0; move < MOVES; move++) {
      const value = [1.37, 0.62, 1.18, 0.85, 1.5][move % 5];
      const asked = await page.evaluate((v) => {
        const controller = Array.from(document.querySelectorAll('.lil-controller'))
          .find((c) => c.querySelector('.lil-name')?.textContent === 'curliness');
        const input = /** @type {HTMLInputElement | null | undefined} */ (controller?.querySelector('input'));
        if (input === null || input === undefined) throw new Error('The page has no curliness field');
        input.value = String(v);
        const at = performance.now();
        input.dispatchEvent(new Event('input', { bubbles: true }));
        return at;
      }, value);
      const status = await waitForHairstyle(page, { strands, recipe: { seed, curliness: value } });
      moves.push({ ...await onScreen(page, asked), workerMs: status.timings.compose + status.timings.keep_out, meshMs: status.timings.meshes });
      progress(`${strands.toLocaleString('en-US')} strands, curliness ${value}: on screen ${seconds(moves[move].shownMs)}, `
        + `whole ${seconds(moves[move].readyMs)} (compose + keep-out ${seconds(moves[move].workerMs)}, the mesh ${seconds(moves[move].meshMs)})`);
    }
    /** @type {{ shownMs: number, readyMs: number, workerMs: number }[]} */
    const rerolls = [];
    for (let roll = 0; roll < Math.max(1, Math.min(runs, 2)); roll++) {
      const before = (await pageStatus(page)).recipe?.curl_seed;
      const asked = await page.evaluate(() => performance.now());
      await page.locator('.lil-controller.lil-function button', { hasText: 're-roll curls' }).click();
      await page.waitForFunction((b) => window.__tress.recipe?.curl_seed !== b && document.body.dataset.state === 'ready', before,
        { timeout: 600_000, polling: 50 });
      const status = await pageStatus(page);
      rerolls.push({ ...await onScreen(page, asked), workerMs: status.timings.total });
      progress(`${strands.toLocaleString('en-US')} strands, curl re-roll: on screen ${seconds(rerolls[roll].shownMs)}, `
        + `whole ${seconds(rerolls[roll].readyMs)} (worker ${seconds(rerolls[roll].workerMs)})`);
    }
    results.interaction.push({ strands, seedList, seeds: median(seeds), moves: median(moves), rerolls: median(rerolls) });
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
  // A second visit: the browser's HTTP cache (and the compiled WASM it keeps) warm.
  const again = await visit(page);
  results.second = { guidesMs: again.guidesMs, readyMs: again.readyMs };
  progress(`second visit: first guides on screen ${seconds(again.guidesMs)}, first hairstyle ${seconds(again.readyMs)}`);
} finally {
  await browser.close();
  await server.stop();
}
results.native = native(results.interaction);
progress(`native: ${JSON.stringify(results.native)}`);

if (options.json !== undefined) writeFileSync(options.json, `${JSON.stringify(results, null, 2)}\n`);
console.log(table(results));

/**
 * Opens the default page: ms from navigation to the first guides on screen and to the first hairstyle drawn.
 *
 * @param {import('playwright-core').Page} page
 */
async function visit(page) {
  await page.goto(`${server.origin}/?backend=wasm`);
  const status = await waitForHairstyle(page, { strands: 10_000 });
  const [guidesMs, readyMs] = await page.evaluate(() => [window.__tress.guidesShown ?? NaN, /** @type {any} */ (window).__firstReady]);
  return { status, guidesMs, readyMs };
}

/**
 * The answer to a request made at `asked` (the page's clock): ms to its first frame done on the
 * GPU (window.__tress.shownAt) and to the whole picture (the page saying ready).
 *
 * @param {import('playwright-core').Page} page
 * @param {number} asked
 */
async function onScreen(page, asked) {
  return page.evaluate(async (at) => {
    // shownAt follows its frame's GPU fence; the page may say ready a poll before.
    for (let i = 0; i < 100 && window.__tress.shownAt === null; i++) await new Promise((r) => setTimeout(r, 10));
    return { shownMs: (window.__tress.shownAt ?? NaN) - at, readyMs: /** @type {any} */ (window).__lastReady - at };
  }, asked);
}

/**
 * Field by field medians of a list of figures.
 *
 * @template {Record<string, number>} T
 * @param {T[]} runs
 * @returns {T}
 */
function median(runs) {
  return /** @type {T} */ (medians(runs));
}

/**
 * Native onnxruntime on the same recipes: `tress generate`'s generator (tress.runtime.generate, one
 * session a graph, a chunk a core) in .venv's Python, warm (a 1,000-strand hairstyle first), each
 * size's seeds as the page ran them; and the process from its start to its first hairstyle.
 *
 * @param {{ strands: number, seedList: number[] }[]} sizes
 */
function native(sizes) {
  const script = `
import json, sys, time
start = time.perf_counter()
from tress.runtime.generate import Recipe, generate
from tress.runtime.package import ModelPackage
package = ModelPackage()
first = generate(package, Recipe(seed=0, strands=10000))
cold = time.perf_counter() - start
out = {"cold_s": cold, "first_total_s": first.timings["total"], "sizes": []}
for strands, seeds in json.loads(sys.argv[1]):
    runs = [generate(package, Recipe(seed=s, strands=strands)).timings for s in seeds]
    runs.sort(key=lambda t: t["total"])
    out["sizes"].append({**runs[len(runs) // 2], "size": strands})
print(json.dumps(out))
`;
  const python = '.venv/bin/python';
  if (!existsSync(python)) return { error: 'no .venv (make .venv): native figures left out' };
  const ran = spawnSync(python, ['-c', script, JSON.stringify(sizes.map((s) => [s.strands, s.seedList]))], { encoding: 'utf8' });
  if (ran.status !== 0) return { error: ran.stderr.trim().split('\n').pop() ?? 'failed' };
  return JSON.parse(ran.stdout);
}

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

/**
 * The interaction figures beside native onnxruntime's on the same recipes, with their ratio.
 *
 * @param {Record<string, any>} r
 */
function interactionTable(r) {
  const n = r.native;
  const ratio = (/** @type {number} */ page, /** @type {number | undefined} */ base) => (base === undefined || !(base > 0) ? '' : `${(page / base).toFixed(2)} x`);
  const rows = [
    ['first guides on screen (navigation →)', seconds(r.guidesMs), '', ''],
    ['first hairstyle drawn (navigation →)', seconds(r.loadMs), n.cold_s === undefined ? '' : `${seconds(1000 * n.cold_s)} (process start → first hairstyle)`,
      ratio(r.loadMs, 1000 * n.cold_s)],
    ['second visit: first guides / first hairstyle', `${seconds(r.second.guidesMs)} / ${seconds(r.second.readyMs)}`, '', ''],
  ];
  for (const i of r.interaction) {
    const base = n.sizes?.find((/** @type {{ size: number }} */ s) => s.size === i.strands);
    const count = i.strands.toLocaleString('en-US');
    const total = base === undefined ? undefined : 1000 * base.total;
    const recompose = base === undefined ? undefined : 1000 * (base.compose + base.keep_out);
    rows.push(
      [`new seed, ${count} strands: on screen / whole`, `${seconds(i.seeds.shownMs)} / ${seconds(i.seeds.readyMs)}`,
        total === undefined ? '' : `${seconds(total)} (generate)`, ratio(i.seeds.shownMs, total)],
      [`curliness move, ${count}: on screen / whole (of which compose + keep-out, the mesh)`,
        `${seconds(i.moves.shownMs)} / ${seconds(i.moves.readyMs)} (${seconds(i.moves.workerMs)}, ${seconds(i.moves.meshMs)})`,
        recompose === undefined ? '' : `${seconds(recompose)} (its compose + keep-out)`, ratio(i.moves.shownMs, recompose)],
      [`curl re-roll, ${count}: on screen / whole`, `${seconds(i.rerolls.shownMs)} / ${seconds(i.rerolls.readyMs)}`,
        total === undefined ? '' : `${seconds(total)} (generate)`, ratio(i.rerolls.shownMs, total)],
    );
  }
  return [
    'on screen: request to its first frame done on the GPU (a share of the strands while the view is busy); whole: to the whole picture '
      + '(SwiftShader draws 10,000 strands in seconds); native: .venv\'s onnxruntime, warm, the same recipes, after the browser closed',
    '',
    '|  | page | native onnxruntime | page / native |',
    '|:---|---:|---:|---:|',
    ...rows.map((row) => `| ${row.join(' | ')} |`),
    ...(n.error === undefined ? [] : ['', `native: ${n.error}`]),
    '',
  ];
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
    `Tress web app, ${r.browser} headless (SwiftShader GL), WASM ${r.threads} threads, ${r.cpus} CPUs (${r.cpu}), `
      + `load average ${r.load.map((/** @type {number} */ l) => l.toFixed(1)).join(' ')} at the start`,
    '',
    ...interactionTable(r),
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
    ...(r.open === undefined ? [] : [`| open the saved .obj | | ${seconds(r.open.ms)} | ${seconds(r.open.stallMs)} |`]),
  ];
  return lines.join('\n');
}
