// The keep-out stage (training/tress/keepout.py, tress.synth.relax.settle with a ramp): strands
// with a point inside the head are re-placed point after point from the root, each point pushed
// out along the head's normal and put back at its segment's length from its predecessor, so the
// strand slides along the skin. Roots never move; segment lengths are kept. A point d inside
// goes to min(margin, ramp d) above the skin. The arithmetic is Python's, in its order and
// precisions (headGrid.ts), so the strands are Python's to rounding.
import type { HeadGrid } from './headGrid';

/**
 * @param strands n * points * 3 float32, strand-major, root first (not modified).
 * @returns the strands out of the head, a new array.
 */
export function keepOut(strands: Float32Array, points: number, grid: HeadGrid): Float32Array {
  const size = points * 3;
  if (points < 2 || strands.length % size !== 0) {
    throw new Error(`keepOut needs strands of ${points} points (${size} values each), got ${strands.length} values`);
  }
  const out = new Float32Array(strands);
  const x = new Float64Array(size);
  const rest = new Float64Array(points - 1);
  const work = new Workspace();
  for (let s = 0; s < strands.length / size; s++) {
    const offset = s * size;
    if (!reachesIn(strands, offset, points, grid)) continue;
    for (let k = 0; k < size; k++) x[k] = strands[offset + k];
    for (let i = 1; i < points; i++) {
      const a = 3 * i;
      const dx = x[a] - x[a - 3];
      const dy = x[a + 1] - x[a - 2];
      const dz = x[a + 2] - x[a - 1];
      rest[i - 1] = Math.sqrt(dx * dx + dy * dy + dz * dz);
    }
    for (let round = 0; round < grid.spec.rounds; round++) {
      if (round > 0 && !reachesIn(x, 0, points, grid)) break;
      walk(x, rest, points, grid, work);
    }
    for (let k = 0; k < size; k++) out[offset + k] = x[k];
  }
  return out;
}

/** Whether a point past the root is inside the head; the nearest node culls the far ones. */
function reachesIn(x: ArrayLike<number>, offset: number, points: number, grid: HeadGrid): boolean {
  const step = grid.spec.step;
  for (let i = 1; i < points; i++) {
    const a = offset + 3 * i;
    if (grid.nearest(x[a], x[a + 1], x[a + 2]) < step && grid.distance(x[a], x[a + 1], x[a + 2]) < 0) return true;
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
      const d = grid.distance(q[0], q[1], q[2], w.n);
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
