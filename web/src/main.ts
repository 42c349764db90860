// Entry point: finds the page's elements and starts the app. `?backend=wasm` (or webgpu) forces a
// backend, for comparing them and for machines whose WebGPU adapter misbehaves; `?threads=N`
// (1 to 16) sets the WASM threads instead of taking them from the cores.
import { App } from './App';
import { ErrorBanner } from './ui/ErrorBanner';
import { publish } from './ui/pageState';
import type { EngineChoice } from './worker/messages';

function element(id: string): HTMLElement {
  const found = document.getElementById(id);
  if (found === null) throw new Error(`index.html has no #${id}`);
  return found;
}

function engineChoice(): EngineChoice {
  const query = new URLSearchParams(location.search);
  const backend = query.get('backend');
  const threads = Number(query.get('threads'));
  return {
    backend: backend === 'wasm' || backend === 'webgpu' ? backend : 'auto',
    threads: Number.isInteger(threads) && threads >= 1 && threads <= 16 ? threads : null,
  };
}

const errors = new ErrorBanner(element('error'));
// Whatever escapes the app still reaches the page, not only the console.
window.addEventListener('error', (event) => errors.show(event.message));
window.addEventListener('unhandledrejection', (event) => {
  errors.show(event.reason instanceof Error ? event.reason.message : String(event.reason));
});

function start(): void {
  try {
    new App(
      { viewport: element('viewport'), panel: element('panel'), stats: element('stats'), progress: element('progress'),
        error: element('error'), notice: element('notice'), help: element('help'),
        helpButton: element('help-button') as HTMLButtonElement },
      new URL('models/', document.baseURI),
      engineChoice(),
    );
  } catch (error) {
    errors.show(`Tress could not start: ${error instanceof Error ? error.message : String(error)}`);
    publish({ state: 'error' });
  }
}

// The page is painted first, with index.html's picture of the head: the app's WebGL context holds
// the page's thread for most of a second on a software renderer, and the first paint waited for it.
// A hidden tab has no frames, hence the timer.
let started = false;
const startOnce = (): void => {
  if (started) return;
  started = true;
  start();
};
requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(startOnce)));
setTimeout(startOnce, 500);
