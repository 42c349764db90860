// CurlBands (web/src/hair/curlBands.ts): a strand as root + low band + curliness x curl band, kept
// out of the head, against compose and keepOut run in full, on Python's compose vectors and on the
// keep-out vectors' strands (which reach into the head).
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { N_POINTS } from '../../web/src/hair/compose';
import { CurlBands } from '../../web/src/hair/curlBands';
import { decompose } from '../../web/src/hair/decompose';
import { HeadGrid } from '../../web/src/hair/headGrid';
import { evenOffsets, KeepOut, keepOut } from '../../web/src/hair/keepOut';
import { compose } from '../../web/src/hair/compose';
import { fromDense } from '../../web/src/io/hairstyle';
import { parseManifest } from '../../web/src/worker/pipeline';
import { decode, maxAbsDiff, readVectors, ROOT, type Encoded } from './vectors';

const MODELS = `${ROOT}web/public/models/`;
const manifest = parseManifest(JSON.parse(readFileSync(`${MODELS}manifest.json`, 'utf8')));
const grid = new HeadGrid(new Uint8Array(readFileSync(`${MODELS}${manifest.head_grid.file}`)), manifest.head_grid);
const f32 = (e: Encoded): Float32Array => decode(e) as Float32Array;

/** The bands of root, low, high filled in two parts, composed at `curliness` into a new array. */
function viaBands(root: Float32Array, low: Float32Array, high: Float32Array, curliness: number): { bands: CurlBands; strands: Float32Array } {
  const n = root.length / 3;
  const bands = new CurlBands(root);
  const half = n >> 1;
  const part = (a: Float32Array, size: number, from: number, to: number): Float32Array => a.subarray(from * size, to * size);
  bands.set(0, half, part(low, 48, 0, half), part(high, 96, 0, half));
  bands.set(half, n - half, part(low, 48, half, n), part(high, 96, half, n));
  const strands = new Float32Array(n * N_POINTS * 3);
  bands.compose(curliness, new KeepOut(grid, N_POINTS), strands);
  return { bands, strands };
}

function sameBits(a: Float32Array, b: Float32Array): boolean {
  return Buffer.from(a.buffer, a.byteOffset, a.byteLength).equals(Buffer.from(b.buffer, b.byteOffset, b.byteLength));
}

describe('CurlBands', () => {
  // Strands that reach into the head (the keep-out vectors), split into bands as the page's edits do.
  const inside = f32(readVectors<{ strands: Encoded }>('keep_out.json').strands);
  const spectrum = decompose(fromDense(inside.length / (3 * N_POINTS), N_POINTS, inside));
  const composeVectors = readVectors<{ root: Encoded; low: Encoded; high: Encoded }>('compose.json');
  const cases = [
    { name: 'the compose vectors', root: f32(composeVectors.root), low: f32(composeVectors.low), high: f32(composeVectors.high) },
    { name: 'strands reaching into the head', root: spectrum.root, low: spectrum.low, high: spectrum.high },
  ];
  for (const { name, root, low, high } of cases) {
    it(`composes ${name} as compose and keepOut do, within rounding, roots bit for bit`, () => {
      const n = root.length / 3;
      for (const curliness of [0, 0.35, 1, 2.5]) {
        const { strands } = viaBands(root, low, high, curliness);
        const composed = compose(root, low, high, curliness);
        const full = keepOut(composed, evenOffsets(n, N_POINTS), grid);
        // The bands are float32, compose's sums float64: a float32 rounding apart before keep-out,
        // which leaves that alone in the strands it leaves alone and may magnify it in those it
        // re-places (docs/generation.md's bounds).
        const strand = (a: Float32Array, s: number): Float32Array => a.subarray(s * N_POINTS * 3, (s + 1) * N_POINTS * 3);
        for (let s = 0; s < n; s++) {
          const alone = sameBits(strand(full, s), strand(composed, s));
          expect(maxAbsDiff(strand(strands, s), strand(full, s))).toBeLessThanOrEqual(alone ? 1e-6 : 3e-3);
        }
        for (let s = 0; s < n; s++) {
          expect(Array.from(strands.subarray(s * N_POINTS * 3, s * N_POINTS * 3 + 3))).toEqual(Array.from(root.subarray(3 * s, 3 * s + 3)));
        }
      }
    });
  }

  it('recurled keeps the roots and low band, and new curls compose as a fresh set of bands does', () => {
    const { root, low, high } = cases[1];
    const n = root.length / 3;
    const { bands } = viaBands(root, low, high, 1);
    const other = Float32Array.from(high, (v, i) => v * (1 + (i % 7) / 10));
    const recurled = bands.recurled();
    recurled.set(0, n, null, other);
    expect(recurled.root).toBe(bands.root);
    expect(recurled.low).toBe(bands.low);
    const out = new Float32Array(n * N_POINTS * 3);
    recurled.compose(1.5, new KeepOut(grid, N_POINTS), out);
    expect(sameBits(out, viaBands(root, low, other, 1.5).strands)).toBe(true);
  });

  it("moves strands to another curliness along the curl band as the page's mesh does: within 1e-5 m of composing there where keep-out leaves both alone", () => {
    const { root, low, high } = cases[1];
    const n = root.length / 3;
    const size = N_POINTS * 3;
    const from = 1;
    const { bands, strands } = viaBands(root, low, high, from);
    for (const to of [0, 0.6, 1.4, 2]) {
      const exact = viaBands(root, low, high, to).strands;
      const plain = compose(root, low, high, to);
      let alone = 0;
      let moved = 0;
      for (let s = 0; s < n; s++) {
        let far = 0;
        for (let o = s * size; o < (s + 1) * size; o++) {
          // The vertex shader's sum, in float32: the point plus the shift times the curl.
          const preview = Math.fround(strands[o] + Math.fround(Math.fround(to - from) * bands.curl[o]));
          far = Math.max(far, Math.abs(preview - exact[o]));
        }
        const kept = maxAbsDiff(strands.subarray(s * size, (s + 1) * size), compose(root, low, high, from).subarray(s * size, (s + 1) * size)) < 1e-6
          && maxAbsDiff(exact.subarray(s * size, (s + 1) * size), plain.subarray(s * size, (s + 1) * size)) < 1e-6;
        if (kept) {
          alone++;
          expect(far, `strand ${s}, curliness ${from} -> ${to}`).toBeLessThanOrEqual(1e-5);
        } else moved = Math.max(moved, far);
      }
      expect(alone, 'strands keep-out leaves alone at both curlinesses').toBeGreaterThan(0);
      console.log(`curliness ${from} -> ${to}: ${alone} of ${n} strands within 1e-5 m; the others (re-placed by keep-out) at most ${(1e3 * moved).toFixed(2)} mm apart`);
    }
  });

  it('refuses bands of the wrong size and a curliness that is not a number', () => {
    expect(() => new CurlBands(new Float32Array(6), new Float32Array(10))).toThrow('Expected bands of 2 x 100 x 3 values, got 10 and 600');
    expect(() => new CurlBands(new Float32Array(3)).compose(Number.NaN, new KeepOut(grid, N_POINTS), new Float32Array(300)))
      .toThrow('curliness must be finite');
  });
});
