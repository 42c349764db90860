import { defineConfig } from 'vitest/config';

// End-to-end tests (tests/e2e/*.test.ts): chromium against the built app, served once for all of
// them by globalSetup. `make test-e2e` builds first. One file at a time, tests in order: each file
// drives one browser whose page carries state from test to test, and generation needs the CPUs.
export default defineConfig({
  test: {
    include: ['tests/e2e/**/*.test.ts'],
    environment: 'node',
    globalSetup: ['tests/e2e/globalSetup.ts'],
    fileParallelism: false,
    maxWorkers: 1,
    sequence: { concurrent: false, shuffle: false },
    testTimeout: 300_000,
    hookTimeout: 300_000,
    teardownTimeout: 60_000,
  },
});
