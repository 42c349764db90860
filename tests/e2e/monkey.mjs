// A seeded random-action run: drives the built page in headless chromium with N random actions of
// a visitor's (sliders, fields, selects, buttons, camera drags, wheel, keys, share links good and
// hostile, real and junk files, saves) and records page errors, console errors, the error lines
// the page showed and how long each action took until the page answered again. The same seed makes
// the same actions.
//
//   node tests/e2e/monkey.mjs [--actions 1000] [--seed 1] [--json monkey.json] [--port 4173]
//
// After `npm run build`. Exits 1 on a page error, a console error or a hang (the page not
// answering, or not settling at the end). tests/e2e/monkey.test.ts runs a short one in the suite.
import { readdirSync, readFileSync } from 'node:fs';
import { writeFile } from 'node:fs/promises';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { launchBrowser, pageStatus, settled, startPreview, VIEWPORT } from './harness.mjs';

/** @typedef {import('playwright-core').Page} Page */
/** @typedef {{ name: string, mimeType: string, buffer: Buffer }} FilePayload */
/**
 * @typedef {{ index: number, kind: string, detail: string, before: string, ms: number, answerMs?: number, failed?: string }} ActionRecord
 * before: the page's strands and state when it began; ms: from the action's start until the page
 * answered after it; answerMs: the part after the input.
 */
/**
 * @typedef {object} MonkeyReport
 * @property {number} seed
 * @property {ActionRecord[]} actions
 * @property {string[]} pageErrors   uncaught exceptions and rejections in the page
 * @property {string[]} consoleErrors console.error lines (and failed requests that are not the run's own)
 * @property {string[]} errorLines   the distinct texts of the page's error line, for reading
 * @property {string} finalState     document.body.dataset.state after the last action had settled
 * @property {boolean} finalDrawn    whether a last link drew its hairstyle after the run
 */

/** The page answers each action within this or the run counts it as a hang. */
export const HANG_MS = 60_000;
/** How long a control may take to become usable before the action passes it by. */
const ACTION_MS = 2_000;
/** An action's detail when no control of its kind could be used. */
const NONE = 'none usable';
const FIXTURES = fileURLToPath(new URL('../fixtures/hairutil/', import.meta.url));
const READABLE = ['.hair', '.data', '.obj', '.ply', '.bin', '.tfx', '.json'];

/** mulberry32: a small seeded generator, so a run can be repeated. @param {number} seed */
export function random(seed) {
  let state = seed >>> 0;
  const next = () => {
    state = (state + 0x6d2b79f5) >>> 0;
    let t = state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  return {
    next,
    /** @param {number} lo @param {number} hi an integer in [lo, hi] */
    int: (lo, hi) => lo + Math.floor(next() * (hi - lo + 1)),
    /** @template T @param {readonly T[]} items */
    pick: (items) => items[Math.floor(next() * items.length)],
  };
}

/** @param {ReturnType<typeof random>} rng */
function shareLink(rng) {
  const good = () => `#seed=${rng.int(0, 2 ** 32 - 1)}&strands=${rng.pick([1000, 1500, 2000, 5000])}`
    + `&curliness=${rng.pick([0, 0.5, 1, 1.7])}&curl_seed=${rng.int(0, 99)}&temperature=${rng.pick([0.5, 1, 1.5])}`
    + `&guides=${rng.pick([64, 128, 256])}` + rng.pick(['', '&style=any', '&style=prior', '&style=curly']);
  const hostile = [
    '#seed=-1&strands=1500', '#seed=abc', '#strands=1e12', '#strands=0', '#strands=250000', '#curliness=NaN',
    '#temperature=Infinity', '#guides=100000', '#seed=3&strands=1500&style=%3Cscript%3Ealert(1)%3C%2Fscript%3E',
    '#%E0%A4%A', '#seed=3&seed=4', '#' + 'x'.repeat(20_000), '#seed=3&strands=1500&model=another-model',
    '#seed=1.5', '#seed=3&strands=1500&curliness=-2', '#<img src=x onerror=alert(1)>', '#seed=0x10', '#&&&=&=',
    '#seed=3&strands=1500&style=nosuchstyle', '#seed=99999999999999999999',
  ];
  return rng.next() < 0.6 ? good() : rng.pick(hostile);
}

/** @param {ReturnType<typeof random>} rng @returns {FilePayload} */
function someFile(rng) {
  const real = readdirSync(FIXTURES).filter((name) => READABLE.some((ext) => name.endsWith(ext)));
  const kind = rng.int(0, 5);
  const bytes = (/** @type {number} */ n) => Buffer.from(Array.from({ length: n }, () => rng.int(0, 255)));
  if (kind <= 1) {
    const name = rng.pick(real);
    return { name, mimeType: 'application/octet-stream', buffer: readFileSync(join(FIXTURES, name)) };
  }
  if (kind === 2) {
    // A real file cut short or with bytes flipped.
    const name = rng.pick(real);
    const whole = readFileSync(join(FIXTURES, name));
    const buffer = Buffer.from(whole.subarray(0, rng.int(0, whole.length - 1)));
    for (let i = 0; i < rng.int(0, 8) && buffer.length > 0; i++) buffer[rng.int(0, buffer.length - 1)] = rng.int(0, 255);
    return { name, mimeType: 'application/octet-stream', buffer };
  }
  if (kind === 3) {
    const ext = rng.pick([...READABLE, '.usda', '.txt', '.npz', '']);
    return { name: `junk${ext}`, mimeType: 'application/octet-stream', buffer: bytes(rng.int(0, 4096)) };
  }
  if (kind === 4) {
    // Headers that promise more than they hold.
    const hair = Buffer.alloc(128);
    hair.write('HAIR', 0, 'latin1');
    hair.writeUInt32LE(rng.pick([0, 1, 1e9, 2 ** 32 - 1]), 4);
    hair.writeUInt32LE(rng.pick([0, 3, 1e9]), 8);
    const texts = ['ply\nformat ascii 1.0\nelement vertex 99999999\nproperty float x\nend_header\n1 2 3\n',
      'v 1 2 3\nv 4 5 6\nl 1 2\nl 1 99\n', 'v nan nan nan\nv 1 1 1\nl 1 2\n', ''];
    const pick = rng.int(0, texts.length);
    return pick === texts.length ? { name: 'big.hair', mimeType: 'application/octet-stream', buffer: hair }
      : { name: rng.pick(['a.ply', 'b.obj', 'c.obj', 'empty.ply']), mimeType: 'text/plain', buffer: Buffer.from(texts[pick]) };
  }
  const recipes = ['{"seed": 5, "strands": 1200}', '{"seed": -3}', 'not json', '{"strands": 1e9}', '[]',
    '{"format": "tress-recipe", "seed": 7, "strands": 1000, "curliness": 1, "curl_seed": 0, "temperature": 1, "guides": 128}'];
  return { name: 'recipe.json', mimeType: 'application/json', buffer: Buffer.from(rng.pick(recipes)) };
}

/**
 * A random one of the controls `selector` finds that a visitor could use now: shown, scrolled to and
 * not under something else (the help panel, an error line); null when there is none.
 *
 * @param {Page} page
 * @param {string} selector
 * @param {ReturnType<typeof random>} rng
 */
async function control(page, selector, rng) {
  const all = page.locator(selector).filter({ visible: true });
  const count = await all.count();
  if (count === 0) return null;
  const index = rng.int(0, count - 1);
  const one = all.nth(index);
  // Scrolled to, and the checks of a click without the click: it fails while another element
  // would take the click or the control has not come to rest.
  const usable = await one.scrollIntoViewIfNeeded({ timeout: ACTION_MS })
    .then(() => one.click({ trial: true, timeout: ACTION_MS })).then(() => true, () => false);
  return usable ? { one, index } : null;
}

/** The actions and their chances: each kind's upper bound in [0, 1). */
const KINDS = /** @type {const} */ ([[0.12, 'slider'], [0.2, 'field'], [0.27, 'select'], [0.42, 'button'], [0.45, 'folder'],
  [0.57, 'drag'], [0.63, 'wheel'], [0.65, 'double-click'], [0.72, 'key'], [0.75, 'help'], [0.79, 'hash'], [0.83, 'navigate'],
  [0.94, 'open'], [0.98, 'line button'], [1, 'resize']]);

/** @param {ReturnType<typeof random>} rng */
function kindOf(rng) {
  const roll = rng.next();
  return (KINDS.find(([bound]) => roll < bound) ?? KINDS[KINDS.length - 1])[1];
}

/**
 * One action of the kind on the page; returns what it did.
 *
 * @param {Page} page
 * @param {string} origin
 * @param {ReturnType<typeof random>} rng
 * @param {string} kind
 * @returns {Promise<string>}
 */
async function act(page, origin, rng, kind) {
  const view = await page.locator('#viewport canvas').boundingBox();
  const inView = () => view === null ? { x: 300, y: 300 }
    : { x: view.x + view.width * (0.1 + 0.8 * rng.next()), y: view.y + view.height * (0.1 + 0.8 * rng.next()) };
  if (kind === 'slider') {
    const found = await control(page, '#panel .lil-slider', rng);
    if (found === null) return NONE;
    const { one: slider, index } = found;
    const box = await slider.boundingBox();
    if (box === null) return `${index} hidden`;
    const y = box.y + box.height / 2;
    const from = box.x + box.width * rng.next();
    const to = box.x + box.width * rng.next();
    await page.mouse.move(from, y);
    await page.mouse.down();
    const steps = rng.int(1, 10);
    for (let s = 1; s <= steps; s++) await page.mouse.move(from + ((to - from) * s) / steps, y);
    await page.mouse.up();
    return `${index} ${((from - box.x) / box.width).toFixed(2)} -> ${((to - box.x) / box.width).toFixed(2)}`;
  }
  if (kind === 'field') {
    const found = await control(page, '#panel .lil-controller.lil-number:not(.lil-has-slider) input', rng);
    if (found === null) return NONE;
    const { one: field, index } = found;
    const text = rng.pick(['1500', '2000', '0', '-5', 'abc', '1e9', '250000', '1234', '', '3.5', '4294967296', '7']);
    await field.fill(text);
    await field.press(rng.next() < 0.7 ? 'Enter' : 'Tab');
    return `${index} '${text}'`;
  }
  if (kind === 'select') {
    const found = await control(page, '#panel select', rng);
    if (found === null) return NONE;
    const { one: select, index } = found;
    const options = await select.locator('option').evaluateAll((all) => all.map((o) => /** @type {HTMLOptionElement} */ (o).value));
    const value = rng.pick(options);
    await select.selectOption(value);
    return `${index} ${value}`;
  }
  if (kind === 'button' || kind === 'folder') {
    // Buttons, and the titles that open and close folders and the panel.
    const found = await control(page, kind === 'button' ? '#panel .lil-controller.lil-function button' : '#panel .lil-title', rng);
    if (found === null) return NONE;
    const label = (await found.one.textContent()) ?? '';
    await found.one.click();
    return label;
  }
  if (kind === 'drag') {
    const from = inView();
    const to = inView();
    const button = rng.pick(/** @type {const} */ (['left', 'left', 'right', 'middle']));
    await page.mouse.move(from.x, from.y);
    await page.mouse.down({ button });
    const steps = rng.int(2, 12);
    for (let s = 1; s <= steps; s++) await page.mouse.move(from.x + ((to.x - from.x) * s) / steps, from.y + ((to.y - from.y) * s) / steps);
    await page.mouse.up({ button });
    return `${button} ${Math.round(to.x - from.x)},${Math.round(to.y - from.y)}`;
  }
  if (kind === 'wheel') {
    const at = inView();
    await page.mouse.move(at.x, at.y);
    const delta = rng.pick([-600, -120, -40, 40, 120, 600]);
    await page.mouse.wheel(0, delta);
    return String(delta);
  }
  if (kind === 'double-click') {
    const at = inView();
    await page.mouse.dblclick(at.x, at.y);
    return '';
  }
  if (kind === 'key') {
    const key = rng.pick(['r', 'f', 's', 'b', 'R', 'Escape', 'Tab', 'Enter', 'ArrowLeft', 'x', '?', ' ']);
    if (rng.next() < 0.5) await page.mouse.click(inView().x, inView().y);
    await page.keyboard.press(key);
    return key;
  }
  if (kind === 'help') {
    await page.locator(rng.next() < 0.5 ? '#help-button' : '#help button.close').first().click({ timeout: 2_000 }).catch(() => {});
    return '';
  }
  if (kind === 'hash' || kind === 'navigate') {
    const hash = shareLink(rng);
    if (kind === 'hash') {
      await page.evaluate((h) => { location.hash = h; }, hash);
      return hash.slice(0, 80);
    }
    await page.goto(`${origin}/${rng.next() < 0.8 ? '?backend=wasm' : ''}${hash}`, { waitUntil: 'domcontentloaded' });
    return hash.slice(0, 80);
  }
  if (kind === 'open') {
    const file = someFile(rng);
    await page.setInputFiles('input[type=file]', file);
    return `${file.name} (${file.buffer.length} bytes)`;
  }
  if (kind === 'line button') {
    // The error line's "fit anyway" and ×, the notice's ×.
    const found = await control(page, '#error button, #notice button', rng);
    if (found === null) return NONE;
    const label = (await found.one.textContent()) || (await found.one.getAttribute('aria-label')) || '';
    await found.one.click();
    return label;
  }
  const size = rng.pick([{ width: 390, height: 844 }, { width: 800, height: 600 }, VIEWPORT, VIEWPORT]);
  await page.setViewportSize(size);
  return `${size.width} x ${size.height}`;
}

/**
 * Resolves once the page's thread runs a task again; an action may have started a navigation (the
 * backend select reloads the page), so a page that went away is waited for and asked again.
 *
 * @param {Page} page
 */
async function answered(page) {
  for (let tries = 1; ; tries++) {
    try {
      await page.evaluate(() => new Promise((resolve) => setTimeout(resolve, 0)));
      return;
    } catch (error) {
      // The navigation may start after the old page said it was loaded: ask the new one again.
      if (tries === 5 || !(error instanceof Error) || !/context was destroyed|navigat/i.test(error.message)) throw error;
      await page.waitForLoadState('domcontentloaded');
      await page.waitForTimeout(100);
    }
  }
}

/**
 * Runs `actions` seeded random actions on a page already at the app and reports what happened.
 *
 * @param {Page} page
 * @param {{ origin: string, actions: number, seed: number, log?: (line: string) => void }} options
 * @returns {Promise<MonkeyReport>}
 */
export async function runMonkey(page, { origin, actions, seed, log = () => {} }) {
  const rng = random(seed);
  /** @type {MonkeyReport} */
  const report = { seed, actions: [], pageErrors: [], consoleErrors: [], errorLines: [], finalState: '', finalDrawn: false };
  page.on('pageerror', (error) => report.pageErrors.push(error.message));
  page.on('console', (message) => {
    // The run's own aborted downloads and refused links are not the page's errors; chromium logs them all.
    if (message.type() === 'error' && !/net::ERR_ABORTED/.test(message.text())) report.consoleErrors.push(message.text());
  });
  page.on('dialog', (dialog) => {
    report.pageErrors.push(`a ${dialog.type()} dialog: ${dialog.message()}`);
    void dialog.dismiss();
  });
  page.on('download', (download) => void download.delete().catch(() => {}));
  page.on('filechooser', (chooser) => void chooser.setFiles(someFile(rng)).catch(() => {}));
  page.setDefaultTimeout(HANG_MS);
  const errorLine = page.locator('#error .message');
  for (let index = 0; index < actions; index++) {
    const start = performance.now();
    /** @type {ActionRecord} */
    let record;
    const before = await page.evaluate(() => `${window.__tress.strands} strands, ${document.body.dataset.state}`).catch(() => '');
    const kind = kindOf(rng);
    try {
      const detail = await act(page, origin, rng, kind);
      const acted = performance.now();
      await answered(page);
      record = { index, kind, detail, before, ms: performance.now() - start, answerMs: performance.now() - acted };
    } catch (error) {
      record = { index, kind, detail: '', before, ms: performance.now() - start, failed: error instanceof Error ? error.message.split('\n')[0] : String(error) };
    }
    report.actions.push(record);
    log(`${String(index).padStart(4)} ${record.kind.padEnd(12)} ${record.ms.toFixed(0).padStart(6)} ms (${(record.answerMs ?? 0).toFixed(0).padStart(5)})  ${record.failed ?? record.detail}  [${before}]`);
    if (await errorLine.isVisible().catch(() => false)) {
      const text = (await errorLine.textContent().catch(() => '')) ?? '';
      if (text !== '' && !report.errorLines.includes(text)) {
        report.errorLines.push(text);
        log(`       error line: ${text.slice(0, 160)}`);
      }
    }
  }
  await settled(page, 10 * HANG_MS).catch(() => {});
  report.finalState = (await pageStatus(page).catch(() => ({ state: 'unanswered' }))).state;
  // Still usable: a plain link draws its hairstyle.
  try {
    await page.goto(`${origin}/?backend=wasm#seed=1&strands=1000&curliness=1&curl_seed=0&temperature=1&guides=128`);
    await page.waitForFunction(() => document.body.dataset.state === 'ready' && window.__tress.strands === 1000, null, { timeout: 10 * HANG_MS, polling: 250 });
    report.finalDrawn = true;
  } catch {
    report.finalDrawn = false;
  }
  return report;
}

/** The figures of a run: counts, the slowest actions, the durations' spread. */
/** @param {MonkeyReport} report */
export function summary(report) {
  const ms = report.actions.map((a) => a.ms).sort((a, b) => a - b);
  const at = (/** @type {number} */ q) => ms[Math.min(ms.length - 1, Math.floor(q * ms.length))] ?? 0;
  const slowest = [...report.actions].sort((a, b) => b.ms - a.ms).slice(0, 8)
    .map((a) => `#${a.index} ${a.kind} ${a.detail.slice(0, 40)} [${a.before}] ${(a.ms / 1000).toFixed(1)} s (answered ${((a.answerMs ?? 0) / 1000).toFixed(1)} s after the input)`);
  /** @type {Record<string, number>} */
  const kinds = {};
  for (const a of report.actions) kinds[a.kind] = (kinds[a.kind] ?? 0) + 1;
  return {
    seed: report.seed,
    actions: report.actions.length,
    pageErrors: report.pageErrors.length,
    consoleErrors: report.consoleErrors.length,
    failedActions: report.actions.filter((a) => a.failed !== undefined).length,
    over10s: report.actions.filter((a) => a.ms > 10_000).length,
    medianMs: Math.round(at(0.5)),
    p95Ms: Math.round(at(0.95)),
    maxMs: Math.round(at(1)),
    slowest,
    kinds,
    distinctErrorLines: report.errorLines.length,
    finalState: report.finalState,
    finalDrawn: report.finalDrawn,
  };
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const { values: options } = parseArgs({
    options: {
      actions: { type: 'string', default: '1000' },
      seed: { type: 'string', default: '1' },
      json: { type: 'string' },
      port: { type: 'string' },
      quiet: { type: 'boolean', default: false },
    },
  });
  const server = await startPreview({ port: options.port === undefined ? undefined : Number(options.port), quiet: true });
  // No WebGPU adapter: a machine without a GPU, where choosing webgpu falls back to WASM.
  const browser = await launchBrowser({ webgpu: false });
  try {
    const context = await browser.newContext({ viewport: VIEWPORT, acceptDownloads: true });
    const page = await context.newPage();
    await page.goto(`${server.origin}/?backend=wasm`);
    await settled(page);
    const report = await runMonkey(page, {
      origin: server.origin, actions: Number(options.actions), seed: Number(options.seed),
      log: options.quiet ? undefined : (line) => console.log(line),
    });
    const figures = summary(report);
    console.log(JSON.stringify(figures, null, 2));
    for (const line of [...report.pageErrors, ...report.consoleErrors]) console.log(`error: ${line}`);
    console.log('error lines the page showed:');
    for (const line of report.errorLines) console.log(`  ${line.slice(0, 200)}`);
    if (options.json !== undefined) await writeFile(options.json, JSON.stringify({ figures, ...report }, null, 2));
    if (figures.pageErrors + figures.consoleErrors > 0 || !figures.finalDrawn || figures.failedActions > 0) process.exitCode = 1;
  } finally {
    await browser.close();
    await server.stop();
  }
}
