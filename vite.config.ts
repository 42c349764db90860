import { defineConfig } from 'vite';

// Cross-origin isolation gives the worker SharedArrayBuffer, which multi-threaded WASM needs.
const isolation = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

export default defineConfig({
  root: 'web',
  publicDir: 'public',
  // three.js alone is over 500 kB minified: the default 500 kB limit would warn on every build.
  build: { outDir: '../dist', emptyOutDir: true, chunkSizeWarningLimit: 1000 },
  server: { headers: isolation },
  preview: { headers: isolation },
  // Pre-bundling would move onnxruntime-web away from its .wasm files, which it finds through import.meta.url.
  optimizeDeps: { exclude: ['onnxruntime-web'] },
  worker: { format: 'es' },
});
