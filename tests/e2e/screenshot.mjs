// Serves the built app (dist/, `npm run build` first) with `vite preview`, opens it in Debian's
// chromium, waits for the first hairstyle to be drawn and saves a screenshot.
//
//   node tests/e2e/screenshot.mjs [--out shot.png] [--page '?backend=wasm#seed=3&...']
//                                 [--view 'side by side'] [--open tests/fixtures/hairutil/Bangs_100.data]
//                                 [--set 'dense strands=3000'] [--click 'densify guides']
//                                 [--help] [--port 4173]
//
// --view picks a view mode in the panel and --open gives the page a file, both after the first
// hairstyle is drawn; then each --set types a value into the panel field of that name and each
// --click presses the panel button of that name, waiting for the page to settle (an edit of the
// opened file, say); --help opens the about/help panel before the shot. Prints window.__tress; exits 1 when the page ends in an error instead of a
// hairstyle. CHROMIUM overrides the browser path (/usr/bin/chromium).
import { parseArgs } from 'node:util';
import { launchBrowser, newPage, pageStatus, settled, startPreview } from './harness.mjs';

const { values: options } = parseArgs({
  options: {
    out: { type: 'string', default: '/tmp/tress-shot.png' },
    page: { type: 'string', default: '?backend=wasm' },
    view: { type: 'string' },
    open: { type: 'string' },
    set: { type: 'string', multiple: true, default: [] },
    click: { type: 'string', multiple: true, default: [] },
    help: { type: 'boolean', default: false },
    port: { type: 'string', default: '4173' },
  },
});

const server = await startPreview({ port: Number(options.port) });
/** @type {import('playwright-core').Browser | undefined} */
let browser;
try {
  browser = await launchBrowser();
  const page = await newPage(browser);
  const started = Date.now();
  await page.goto(`${server.origin}/${options.page}`);
  await settled(page);
  if (options.view !== undefined) {
    // The view folder's "show" select (the panel may have other selects).
    await page.locator('.lil-controller').filter({ has: page.locator('.lil-name', { hasText: /^show$/ }) })
      .locator('select').selectOption(options.view);
    await settled(page);
  }
  if (options.open !== undefined) {
    await page.setInputFiles('input[type=file]', options.open);
    // The page reads the file before its state moves, so wait for the opened hairstyle (it has no
    // recipe) or for the error the page shows while keeping the old one.
    await page.waitForFunction(() => (document.body.dataset.state === 'ready' && window.__tress.recipe === null)
      || !document.getElementById('error')?.hidden, null, { timeout: 60_000, polling: 250 });
  }
  const named = (/** @type {string} */ name) => page.locator('.lil-controller')
    .filter({ has: page.locator('.lil-name', { hasText: new RegExp(`^${name.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')}$`) }) });
  for (const assignment of options.set) {
    const [name, value] = assignment.split('=');
    const field = named(name).locator('input').first();
    await field.fill(value);
    await field.press('Enter');
  }
  for (const name of options.click) {
    await named(name).locator('button').click();
    // A request the click sends leaves 'ready' at once, then comes back to it (or to 'error'); one
    // the page refuses itself (its error line) never leaves it.
    await page.waitForFunction(() => document.body.dataset.state !== 'ready', null, { timeout: 5_000 }).catch(() => {});
    await settled(page);
  }
  if (options.help) await page.locator('#help-button').click();
  const status = await pageStatus(page);
  console.log(JSON.stringify({ seconds: (Date.now() - started) / 1000, ...status }, null, 2));
  await page.screenshot({ path: options.out });
  console.log(`screenshot: ${options.out}`);
  if (status.state !== 'ready') process.exitCode = 1;
} finally {
  await browser?.close();
  await server.stop();
}
