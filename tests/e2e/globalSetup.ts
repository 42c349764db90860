// Serves dist/ once for every e2e test file and empties the artefact folder.
import { mkdirSync, rmSync } from 'node:fs';
import type { TestProject } from 'vitest/node';
import { ARTIFACTS, startPreview } from './harness.mjs';

declare module 'vitest' {
  export interface ProvidedContext {
    /** http://127.0.0.1:<port> of the `vite preview` server. */
    origin: string;
  }
}

export default async function setup(project: TestProject): Promise<() => Promise<void>> {
  rmSync(ARTIFACTS, { recursive: true, force: true });
  mkdirSync(ARTIFACTS, { recursive: true });
  const server = await startPreview({ quiet: true });
  project.provide('origin', server.origin);
  return server.stop;
}
