// Entry point: finds the page's elements and starts the app. `?backend=wasm` (or webgpu) forces a
// backend, for comparing them and for machines whose WebGPU adapter misbehaves.
import { App } from './App';
import { ErrorBanner } from './ui/ErrorBanner';
import { publish } from './ui/pageState';
import type { BackendChoice } from './worker/messages';

function element(id: string): HTMLElement {
  const found = document.getElementById(id);
  if (found === null) throw new Error(`index.html has no #${id}`);
  return found;
}

function backendChoice(): BackendChoice {
  const asked = new URLSearchParams(location.search).get('backend');
  return asked === 'wasm' || asked === 'webgpu' ? asked : 'auto';
}

const errors = new ErrorBanner(element('error'));
// Whatever escapes the app still reaches the page, not only the console.
window.addEventListener('error', (event) => errors.show(event.message));
window.addEventListener('unhandledrejection', (event) => {
  errors.show(event.reason instanceof Error ? event.reason.message : String(event.reason));
});

try {
  new App(
    { viewport: element('viewport'), panel: element('panel'), stats: element('stats'), progress: element('progress'), error: element('error') },
    new URL('models/', document.baseURI),
    backendChoice(),
  );
} catch (error) {
  errors.show(`Tress could not start: ${error instanceof Error ? error.message : String(error)}`);
  publish({ state: 'error' });
}
