// Serves the built app (dist/, `npm run build` first) with `vite preview`, opens it in Debian's
// chromium, waits for the first hairstyle to be drawn and saves a screenshot.
//
//   node tests/e2e/screenshot.mjs [--out shot.png] [--page '?backend=wasm#seed=3&...']
//                                 [--view 'side by side'] [--open tests/fixtures/hairutil/Bangs_100.data]
//
// --view picks a view mode in the panel and --open gives the page a file, both after the first
// hairstyle is drawn. Prints window.__tress; exits 1 when the page ends in an error instead of a
// hairstyle. CHROMIUM overrides the browser path (/usr/bin/chromium).
import { spawn } from 'node:child_process';
import { parseArgs } from 'node:util';
import { chromium } from 'playwright-core';

const PORT = 4173;
const { values: options } = parseArgs({
  options: {
    out: { type: 'string', default: '/tmp/tress-shot.png' },
    page: { type: 'string', default: '?backend=wasm' },
    view: { type: 'string' },
    open: { type: 'string' },
  },
});
const origin = `http://localhost:${PORT}`;

// vite's own script, not npx, so that killing the child stops the server.
const server = spawn(process.execPath, ['node_modules/vite/bin/vite.js', 'preview', '--port', String(PORT), '--strictPort'], {
  stdio: 'inherit',
});
let browser;
try {
  await waitForServer(origin, 30_000);
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    // Software GL and WebGPU: this runs on machines without a GPU.
    args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--enable-unsafe-webgpu'],
  });
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on('console', (message) => console.log(`[page ${message.type()}] ${message.text()}`));
  page.on('pageerror', (error) => console.log(`[page error] ${error.message}`));
  page.on('response', (response) => {
    if (response.status() >= 400) console.log(`[page http ${response.status()}] ${response.url()}`);
  });
  const started = Date.now();
  await page.goto(`${origin}/${options.page}`);
  await settled(page);
  if (options.view !== undefined) {
    await page.selectOption('.lil-gui select', options.view);
    await settled(page);
  }
  if (options.open !== undefined) {
    await page.setInputFiles('input[type=file]', options.open);
    // The page reads the file before its state moves, so wait for the opened hairstyle (it has no
    // recipe) or for the error the page shows while keeping the old one.
    await page.waitForFunction(() => (document.body.dataset.state === 'ready' && window.__tress.recipe === null)
      || !document.getElementById('error')?.hidden, null, { timeout: 60_000, polling: 250 });
  }
  const status = await page.evaluate(() => ({
    ...window.__tress,
    error: document.getElementById('error')?.hidden ? null : document.getElementById('error')?.textContent,
    stats: document.getElementById('stats')?.textContent,
    hash: location.hash,
    isolated: window.crossOriginIsolated,
  }));
  console.log(JSON.stringify({ seconds: (Date.now() - started) / 1000, ...status }, null, 2));
  await page.screenshot({ path: options.out });
  console.log(`screenshot: ${options.out}`);
  if (status.state !== 'ready') process.exitCode = 1;
} finally {
  await browser?.close();
  server.kill();
}

/** Waits for the page to finish what it is doing: drawn, or failed. */
async function settled(page) {
  // Every request and every opened file moves the state off 'ready' at once, so a state left from
  // before is never taken for the answer.
  await page.waitForFunction(() => ['ready', 'error'].includes(document.body.dataset.state ?? ''), null, {
    timeout: 600_000, polling: 500,
  });
}

async function waitForServer(url, ms) {
  const deadline = Date.now() + ms;
  for (;;) {
    try {
      if ((await fetch(url)).ok) return;
    } catch {
      // not listening yet
    }
    if (Date.now() > deadline) throw new Error(`vite preview did not answer at ${url} within ${ms / 1000} s`);
    await new Promise((resolve) => setTimeout(resolve, 250));
  }
}
