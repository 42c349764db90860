// Fitting opened hairstyles onto the scalp (web/src/hair/align.ts) on the hairutil fixtures
// (CT2Hair scans: millimetres, +X up), against what training/tress/align.py finds for them.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { alignToScalp, FIT_THRESHOLD, guessAxes, rootDistance } from '../../web/src/hair/align';
import { HeadGrid } from '../../web/src/hair/headGrid';
import { readHairstyle } from '../../web/src/io/formats';
import { parseManifest } from '../../web/src/worker/pipeline';
import { ROOT } from './vectors';

const MODELS = `${ROOT}web/public/models/`;
const manifest = parseManifest(JSON.parse(readFileSync(`${MODELS}manifest.json`, 'utf8')));
const grid = new HeadGrid(new Uint8Array(readFileSync(`${MODELS}${manifest.head_grid.file}`)), manifest.head_grid);
const fixture = (name: string) => readHairstyle(name, new Uint8Array(readFileSync(`${ROOT}tests/fixtures/hairutil/${name}`)));

describe('alignToScalp', () => {
  // align.py (up auto, front auto, no yaw): Bangs +x/-y scale 0.00116, roots median 4.6 mm;
  // Curly +x/+z scale 0.00122, roots median 2.3 mm.
  for (const [name, up, front, scale, medianMm] of [
    ['Bangs_100.data', '+x', '-y', 0.00116, 4.6], ['Curly_100.ply', '+x', '+z', 0.00122, 2.3],
  ] as const) {
    it(`puts ${name} on the scalp as tress align does`, () => {
      const h = fixture(name);
      expect(guessAxes(h)).toEqual({ up, front });
      expect(rootDistance(h, grid)).toBeGreaterThan(FIT_THRESHOLD);
      const fit = alignToScalp(h, grid);
      expect(fit.scale / scale).toBeGreaterThan(0.9);
      expect(fit.scale / scale).toBeLessThan(1.1);
      expect(fit.rootMedianMm).toBeLessThan(medianMm * 1.5 + 1);
      // Snapped: every root on the skin, strands moved rigidly (lengths scaled only).
      expect(rootDistance(fit.hairstyle, grid)).toBeLessThan(1e-4);
      expect(fit.hairstyle.offsets).toEqual(h.offsets);
      const length = (p: Float32Array, i: number) => Math.hypot(p[3 * i + 3] - p[3 * i], p[3 * i + 4] - p[3 * i + 1], p[3 * i + 5] - p[3 * i + 2]);
      expect(length(fit.hairstyle.points, 0) / length(h.points, 0)).toBeCloseTo(fit.scale, 5);
    });
  }

  it('refuses an empty hairstyle', () => {
    expect(() => alignToScalp({ points: new Float32Array(0), offsets: new Uint32Array([0]), dropped: 0 }, grid))
      .toThrow('Expected a hairstyle with at least one strand');
  });
});
