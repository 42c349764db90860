// The keep-out stage (training/tress/runtime/keepout.py, tress.placement.relax.settle with a ramp): strands
// with a point inside the head are re-placed point after point from the root, each point pushed
// out along the head's normal and put back at its segment's length from its predecessor, so the
// strand slides along the skin. Roots never move; segment lengths are kept. A point d inside
// goes to min(margin, ramp d) above the skin. The arithmetic is Python's, in its order and
// precisions (headGrid.ts), so the strands are Python's to rounding.
//
// The face's keep-out (Python's keepout.Face), for a style without a fringe: a strand that enters
// the box in front of the face is walked again from the root with its own segments, each that
// would end in the box turned toward the strand's side by the least of the manifest's turns that
// keeps it out; the head's keep-out runs before it and again after, on the strands it turned, and
// the face's once more on those the head's slid back in.
import type { FaceSpec, HeadGrid } from './headGrid';

/**
 * @param points xyz of every strand's points back to back, root first (not modified).
 * @param offsets (N + 1) strand i is points offsets[i] .. offsets[i + 1] - 1.
 * @returns the strands out of the head, a new array.
 */
export function keepOut(points: Float32Array, offsets: ArrayLike<number>, grid: HeadGrid, clearFace = false): Float32Array {
  const n = offsets.length - 1;
  if (n < 0 || offsets[0] !== 0 || 3 * offsets[n] !== points.length) {
    throw new Error(`keepOut needs offsets from 0 to the ${points.length / 3} points, got ${offsets.length} offsets ending at ${offsets[n]}`);
  }
  const out = new Float32Array(points);
  let longest = 0;
  for (let s = 0; s < n; s++) longest = Math.max(longest, offsets[s + 1] - offsets[s]);
  const stage = new KeepOut(grid, longest, clearFace);
  for (let s = 0; s < n; s++) stage.strand(out, 3 * offsets[s], offsets[s + 1] - offsets[s]);
  return out;
}

/**
 * The stage one strand at a time, in place, with its room for a strand of up to `longest` points;
 * clearFace: the face's keep-out too.
 */
export class KeepOut {
  private readonly x: Float64Array;
  private readonly rest: Float64Array;
  private readonly work = new Workspace();
  private readonly face: FaceBox | null;

  constructor(private readonly grid: HeadGrid, longest: number, clearFace = false) {
    this.x = new Float64Array(3 * longest);
    this.rest = new Float64Array(Math.max(longest - 1, 0));
    this.face = clearFace ? new FaceBox(grid.spec.face, longest) : null;
  }

  /** Keeps the strand of `count` points at points[offset..] out of the head (and the face). */
  strand(points: Float32Array, offset: number, count: number): void {
    if (3 * count > this.x.length) throw new Error(`KeepOut has room for ${this.x.length / 3} points a strand, got ${count}`);
    this.outOfHead(points, offset, count);
    if (this.face !== null && this.face.entered(points, offset, count)) {
      this.face.turnAside(points, offset, count, this.x, this.rest);
      this.outOfHead(points, offset, count);
      // The head's walk can slide a strand back into the box: the face's walk has the last word.
      if (this.face.entered(points, offset, count)) this.face.turnAside(points, offset, count, this.x, this.rest);
    }
  }

  /** Re-places the strand when it reaches into the head. */
  private outOfHead(points: Float32Array, offset: number, count: number): void {
    const { x, rest, grid, work } = this;
    if (count < 2 || !reachesIn(points, offset, count, grid)) return;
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

/** Whether (x, y, z) is strictly inside the box of corners lo and hi. */
function inBox(x: number, y: number, z: number, lo: readonly number[], hi: readonly number[]): boolean {
  return x > lo[0] && x < hi[0] && y > lo[1] && y < hi[1] && z > lo[2] && z < hi[2];
}

/**
 * The face's keep-out box, grown by its margin, and its turns (Python's keepout.Face), with room
 * for the segments of a strand of up to `longest` points.
 */
class FaceBox {
  private readonly lo: number[];
  private readonly hi: number[];
  private readonly centre: number;
  private readonly step: Float64Array;

  constructor(private readonly spec: FaceSpec, longest: number) {
    this.lo = spec.lo.map((v) => v - spec.margin);
    this.hi = spec.hi.map((v) => v + spec.margin);
    this.centre = (this.lo[0] + this.hi[0]) / 2;
    this.step = new Float64Array(3 * longest);
  }

  private inside(x: number, y: number, z: number): boolean {
    return inBox(x, y, z, this.lo, this.hi);
  }

  /** Whether a point past the root is in the grown box while the root is outside the face's own (a root never moves). */
  entered(points: ArrayLike<number>, offset: number, count: number): boolean {
    if (inBox(points[offset], points[offset + 1], points[offset + 2], this.spec.lo, this.spec.hi)) return false;
    for (let i = 1; i < count; i++) {
      const a = offset + 3 * i;
      if (this.inside(points[a], points[a + 1], points[a + 2])) return true;
    }
    return false;
  }

  /**
   * Walks the strand from the root with its own segments, each that would end in the grown box
   * turned toward the strand's side (the nearer side where it first would; the side of the face's
   * own box the point before is past, once it is) by the least turn that ends outside; straight
   * sideways if none does. x and rest: room for the strand.
   */
  turnAside(points: Float32Array, offset: number, count: number, x: Float64Array, rest: Float64Array): void {
    const { spec, step } = this; // step: the strand's own segments, before the walk moves it
    for (let k = 0; k < 3 * count; k++) x[k] = points[offset + k];
    for (let i = 1; i < count; i++) {
      const a = 3 * i;
      step[a - 3] = x[a] - x[a - 3];
      step[a - 2] = x[a + 1] - x[a - 2];
      step[a - 1] = x[a + 2] - x[a - 1];
      rest[i - 1] = Math.sqrt(step[a - 3] * step[a - 3] + step[a - 2] * step[a - 2] + step[a - 1] * step[a - 1]);
    }
    let side = 0; // until the strand first meets the box
    for (let i = 1; i < count; i++) {
      const p = 3 * (i - 1);
      const px = x[p];
      const py = x[p + 1];
      const pz = x[p + 2];
      const dx = step[p];
      const dy = step[p + 1];
      const dz = step[p + 2];
      let qx = px + dx;
      let qy = py + dy;
      let qz = pz + dz;
      if (this.inside(qx, qy, qz)) {
        if (side === 0) side = qx > this.centre ? 1 : -1;
        const s = px >= spec.hi[0] ? 1 : px <= spec.lo[0] ? -1 : side;
        const r = rest[i - 1];
        // Straight sideways (out of the face's own box where the point before is) unless a turn ends outside first.
        qx = px + s * r;
        qy = py;
        qz = pz;
        for (let k = 1; k <= spec.turns; k++) {
          const wx = dx + s * ((k * spec.turn_step) * r);
          const norm = Math.sqrt(wx * wx + dy * dy + dz * dz);
          const tx = px + r * (wx / norm);
          const ty = py + r * (dy / norm);
          const tz = pz + r * (dz / norm);
          if (!this.inside(tx, ty, tz)) {
            qx = tx;
            qy = ty;
            qz = tz;
            break;
          }
        }
      }
      x[p + 3] = qx;
      x[p + 4] = qy;
      x[p + 5] = qz;
    }
    for (let k = 0; k < 3 * count; k++) points[offset + k] = x[k];
  }
}
