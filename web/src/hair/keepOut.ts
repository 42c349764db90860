// The keep-out stage (training/tress/runtime/keepout.py, tress.placement.relax.settle with a ramp): strands
// with a point inside the head are re-placed point after point from the root, each point pushed
// out along the head's normal and put back at its segment's length from its predecessor, so the
// strand slides along the skin. Roots never move; segment lengths are kept. A point d inside
// goes to min(margin, ramp d) above the skin. The arithmetic is Python's, in its order and
// precisions (headGrid.ts), so the strands are Python's to rounding.
import type { HeadGrid } from './headGrid';

/**
 * @param points xyz of every strand's points back to back, root first (not modified).
 * @param offsets (N + 1) strand i is points offsets[i] .. offsets[i + 1] - 1.
 * @returns the strands out of the head, a new array.
 */
export function keepOut(points: Float32Array, offsets: ArrayLike<number>, grid: HeadGrid): Float32Array {
  const n = offsets.length - 1;
  if (n < 0 || offsets[0] !== 0 || 3 * offsets[n] !== points.length) {
    throw new Error(`keepOut needs offsets from 0 to the ${points.length / 3} points, got ${offsets.length} offsets ending at ${offsets[n]}`);
  }
  const out = new Float32Array(points);
  let longest = 0;
  for (let s = 0; s < n; s++) longest = Math.max(longest, offsets[s + 1] - offsets[s]);
  const stage = new KeepOut(grid, longest);
  for (let s = 0; s < n; s++) stage.strand(out, 3 * offsets[s], offsets[s + 1] - offsets[s]);
  return out;
}

/** The stage one strand at a time, in place, with its room for a strand of up to `longest` points. */
export class KeepOut {
  private readonly x: Float64Array;
  private readonly rest: Float64Array;
  private readonly work = new Workspace();

  constructor(private readonly grid: HeadGrid, longest: number) {
    this.x = new Float64Array(3 * longest);
    this.rest = new Float64Array(Math.max(longest - 1, 0));
  }

  /** Re-places the strand of `count` points at points[offset..] when it reaches into the head. */
  strand(points: Float32Array, offset: number, count: number): void {
    const { x, rest, grid, work } = this;
    if (count < 2 || !reachesIn(points, offset, count, grid)) return;
    if (3 * count > x.length) throw new Error(`KeepOut has room for ${x.length / 3} points a strand, got ${count}`);
    for (let k = 0; k < 3 * count; k++) x[k] = points[offset + k];
    for (let i = 1; i < count; i++) {
      const a = 3 * i;
      const dx = x[a] - x[a - 3];
      const dy = x[a + 1] - x[a - 2];
      const dz = x[a + 2] - x[a - 1];
      rest[i - 1] = Math.sqrt(dx * dx + dy * dy + dz * dz);
    }
    for (let round = 0; round < grid.spec.rounds; round++) {
      if (round > 0 && !reachesIn(x, 0, count, grid)) break;
      walk(x, rest, count, grid, work);
    }
    for (let k = 0; k < 3 * count; k++) points[offset + k] = x[k];
  }
}

/** Offsets of n strands of p points each. */
export function evenOffsets(n: number, p: number): Uint32Array {
  return Uint32Array.from({ length: n + 1 }, (_, i) => i * p);
}

/**
 * Whether a point past the root is inside the head. Points the grid finds clear are outside for
 * sure; of the others, the nearest node culls the far ones, as Python's does.
 */
function reachesIn(x: ArrayLike<number>, offset: number, points: number, grid: HeadGrid): boolean {
  const step = grid.spec.step;
  for (let i = 1; i < points; i++) {
    const a = offset + 3 * i;
    const px = x[a];
    const py = x[a + 1];
    const pz = x[a + 2];
    if (!grid.clear(px, py, pz) && grid.nearest(px, py, pz) < step && grid.distance(px, py, pz) < 0) return true;
  }
  return false;
}

class Workspace {
  readonly q = new Float64Array(3);
  readonly n = new Float64Array(3);
}

/** One pass from the root outward: settle's loop over the points of one strand. */
function walk(x: Float64Array, rest: Float64Array, points: number, grid: HeadGrid, w: Workspace): void {
  const { margin, ramp } = grid.spec;
  const q = w.q;
  for (let i = 1; i < points; i++) {
    const p = 3 * (i - 1);
    const r = rest[i - 1];
    toward(x, p, x[p + 3], x[p + 4], x[p + 5], r, q);
    // place(): push out, back to the rest length, twice (the length restore can dip back in).
    for (let pass = 0; pass < 2; pass++) {
      // A point the grid finds clear is outside: no push, as the exact read would say.
      const d = grid.clear(q[0], q[1], q[2]) ? 1 : grid.distance(q[0], q[1], q[2], w.n);
      if (d < 0) {
        const push = Math.min(margin, -ramp * d) - d;
        q[0] += push * w.n[0];
        q[1] += push * w.n[1];
        q[2] += push * w.n[2];
      }
      toward(x, p, q[0], q[1], q[2], r, q);
    }
    x[p + 3] = q[0];
    x[p + 4] = q[1];
    x[p + 5] = q[2];
  }
}

/** out = prev + r * unit(target - prev), prev = x[p..p+2]; a zero step stays on prev. */
function toward(x: Float64Array, p: number, tx: number, ty: number, tz: number, r: number, out: Float64Array): void {
  const dx = tx - x[p];
  const dy = ty - x[p + 1];
  const dz = tz - x[p + 2];
  const length = Math.max(Math.sqrt(dx * dx + dy * dy + dz * dz), 1e-12);
  out[0] = x[p] + r * (dx / length);
  out[1] = x[p + 1] + r * (dy / length);
  out[2] = x[p + 2] + r * (dz / length);
}
