// Writes web/public/head.webp, the picture of the head that index.html shows from its first paint
// until the page has drawn the head itself (a second or more on a software renderer): the page's own
// first frame of the head alone, from the start view, square. The view keeps its vertical angle at
// any size, so the picture fits any view at the view's height, centred. Run it after a build when
// the head or the start view changes; e2e app.test.ts fails while the picture differs from the head.
//
//   node tests/e2e/headPicture.mjs [--out web/public/head.webp] [--size 1024]
import { writeFile } from 'node:fs/promises';
import { parseArgs } from 'node:util';
import { launchBrowser, startPreview } from './harness.mjs';

const { values: options } = parseArgs({
  options: { out: { type: 'string', default: 'web/public/head.webp' }, size: { type: 'string', default: '1024' } },
});
const size = Number(options.size);
const server = await startPreview({ quiet: true });
/** @type {import('playwright-core').Browser | undefined} */
let browser;
try {
  browser = await launchBrowser();
  // The panel's column beside a square view.
  const page = await browser.newPage({ viewport: { width: size + 270, height: size } });
  // Without the generation graphs nothing but the head is ever drawn.
  await page.route('**/*.onnx', (route) => route.abort());
  await page.goto(`${server.origin}/?backend=wasm`);
  await page.waitForFunction(() => window.__tress.headDrawn !== null, null, { timeout: 60_000, polling: 50 });
  const url = await page.evaluate(() => document.querySelector('canvas')?.toDataURL('image/webp', 0.8) ?? '');
  if (!url.startsWith('data:image/webp;base64,')) throw new Error('The page gave no webp picture of its canvas');
  const bytes = Buffer.from(url.slice(url.indexOf(',') + 1), 'base64');
  await writeFile(options.out, bytes);
  console.log(`${options.out}: ${size} x ${size}, ${bytes.length} bytes`);
} finally {
  await browser?.close();
  await server.stop();
}
