// A hairstyle in memory: ragged strands as one flat point array plus offsets, mirroring Python's
// tress.core.hairstyle.Hairstyle (N strands, P points in all). Readers keep a file's own units and
// frame.
import constants from '../constants.json';

/** Metres, a strand's width where a hairstyle has none: a typical human hair is 0.05-0.1 mm across
 * (the .usda widths and the .hair header's default thickness; tress.core.hairstyle.DEFAULT_WIDTH,
 * through constants.json). */
export const DEFAULT_WIDTH = constants.files.default_width;

/** N ragged strands, root first.
 *
 * points:  (P * 3) xyz of every strand's points back to back.
 * offsets: (N + 1) strand i is points offsets[i] .. offsets[i + 1] - 1; offsets[0] = 0,
 *          offsets[N] = P.
 * rootUv:  optional (N * 2) scalp uv of each root.
 * guide:   optional (N) 1 where the strand is a guide strand, else 0.
 * width:   optional (N) strand width in the file's units.
 * dropped: how many strands without length (single-point "empty roots", or all points
 *          coinciding) the reader dropped. */
export interface Hairstyle {
  points: Float32Array;
  offsets: Uint32Array;
  rootUv?: Float32Array;
  guide?: Uint8Array;
  width?: Float32Array;
  dropped: number;
}

/** The optional per-strand arrays of a Hairstyle, laid out as there. */
export type Extras = Pick<Hairstyle, 'rootUv' | 'guide' | 'width'>;

/** Invalid hairstyle content: inconsistent arrays, non-finite values, short or zero-length
 * strands (Python's HairstyleError, with the same messages where Python has them). */
export class HairstyleError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'HairstyleError';
  }
}

export function strandCount(h: Hairstyle): number {
  return h.offsets.length - 1;
}

export function pointCount(h: Hairstyle): number {
  return h.points.length / 3;
}

/** Hairstyle of n strands of p points each; points is (n * p * 3), strand after strand. */
export function fromDense(n: number, p: number, points: Float32Array, extras: Extras = {}): Hairstyle {
  if (points.length !== n * p * 3) {
    throw new HairstyleError(`Expected ${n} x ${p} x 3 = ${n * p * 3} coordinates, got ${points.length}`);
  }
  const offsets = new Uint32Array(n + 1);
  for (let i = 0; i <= n; i++) offsets[i] = i * p;
  return { points, offsets, ...extras, dropped: 0 };
}

/** Whether points [start, end) hold one that differs from the first (a strand of nonzero length). */
function hasLength(points: Float32Array, start: number, end: number): boolean {
  for (let q = 3 * (start + 1); q < 3 * end; q++) if (points[q] !== points[3 * start + (q % 3)]) return true;
  return false;
}

/** Hairstyle from points (P * 3) and per-strand point counts (N) summing to P.
 *
 * With dropEmpty, strands without length are dropped with their extras and counted in `dropped`:
 * those of fewer than two points (the "empty roots" USC-HairSalon files hold for bald scalp
 * cells) and those whose points all coincide (root-only strands of files derived from them). */
export function fromCounts(points: Float32Array, counts: ArrayLike<number>, extras: Extras = {},
  dropEmpty = true): Hairstyle {
  let total = 0;
  for (let i = 0; i < counts.length; i++) total += counts[i];
  if (total * 3 !== points.length) {
    throw new HairstyleError(`Strand counts sum to ${total} but there are ${points.length / 3} points`);
  }
  const keep: number[] = [];
  let start = 0;
  for (let i = 0; i < counts.length; i++) {
    if (!dropEmpty || hasLength(points, start, start + counts[i])) keep.push(i);
    start += counts[i];
  }
  const offsets = new Uint32Array(keep.length + 1);
  keep.forEach((s, j) => { offsets[j + 1] = offsets[j] + counts[s]; });
  const out: Hairstyle = { points, offsets, dropped: counts.length - keep.length };
  if (out.dropped > 0) {
    out.points = new Float32Array(3 * offsets[keep.length]);
    let from = 0;
    let strand = 0;
    for (let i = 0; i < counts.length; i++) {
      if (strand < keep.length && keep[strand] === i) {
        out.points.set(points.subarray(3 * from, 3 * (from + counts[i])), 3 * offsets[strand]);
        strand++;
      }
      from += counts[i];
    }
  }
  if (extras.rootUv) out.rootUv = pick(extras.rootUv, keep, 2, counts.length, 'rootUv');
  if (extras.guide) out.guide = pick(extras.guide, keep, 1, counts.length, 'guide');
  if (extras.width) out.width = pick(extras.width, keep, 1, counts.length, 'width');
  return out;
}

function pick<T extends Float32Array | Uint8Array>(values: T, keep: number[], per: number, n: number,
  name: string): T {
  if (values.length !== n * per) throw new HairstyleError(`Expected ${name} of length ${n * per}, got ${values.length}`);
  if (keep.length === n) return values;
  const out = new (values.constructor as new (length: number) => T)(keep.length * per);
  keep.forEach((s, j) => out.set(values.subarray(s * per, (s + 1) * per), j * per));
  return out;
}

/** Throw HairstyleError naming the first bad strand; return h when all are valid.
 *
 * Python checks the array shapes when a Hairstyle is built and the content in validate(); a
 * plain object has no constructor, so both happen here, shapes first. */
export function validate(h: Hairstyle): Hairstyle {
  const n = strandCount(h);
  const p = h.points.length / 3;
  if (!Number.isInteger(p)) throw new HairstyleError(`Expected 3 coordinates per point, got ${h.points.length} values`);
  if (h.offsets.length < 1 || h.offsets[0] !== 0) throw new HairstyleError('Expected offsets of length N + 1 starting at 0');
  for (let i = 0; i < n; i++) {
    if (h.offsets[i + 1] < h.offsets[i]) {
      throw new HairstyleError(`Offsets must be non-decreasing and end at the point count ${p}`);
    }
  }
  if (h.offsets[n] !== p) throw new HairstyleError(`Offsets must be non-decreasing and end at the point count ${p}`);
  for (const [name, per] of [['rootUv', 2], ['guide', 1], ['width', 1]] as const) {
    const values = h[name];
    if (values && values.length !== n * per) {
      throw new HairstyleError(`Expected ${name} of length ${n * per}, got ${values.length}`);
    }
  }
  if (n === 0) throw new HairstyleError('Hairstyle has no strands');
  for (let i = 0; i < h.points.length; i++) {
    if (!Number.isFinite(h.points[i])) {
      const point = Math.floor(i / 3);
      let s = 0;
      while (h.offsets[s + 1] <= point) s++;
      throw new HairstyleError(`Strand ${s} has a non-finite coordinate at point ${point - h.offsets[s]}`);
    }
  }
  for (const [name, values] of [['root_uv', h.rootUv], ['width', h.width]] as const) {
    if (values?.some((v) => !Number.isFinite(v))) throw new HairstyleError(`${name} has a non-finite value`);
  }
  for (let s = 0; s < n; s++) {
    const count = h.offsets[s + 1] - h.offsets[s];
    if (count < 2) throw new HairstyleError(`Strand ${s} has ${count} point(s); at least 2 are needed`);
  }
  // Lengths as Python's Hairstyle.lengths() takes them: differences of one running float64
  // total of segment lengths, so the same (vanishingly short) strands come out as zero.
  let total = 0;
  for (let s = 0; s < n; s++) {
    const before = total;
    for (let j = h.offsets[s]; j + 1 < h.offsets[s + 1]; j++) {
      const dx = h.points[3 * j + 3] - h.points[3 * j];
      const dy = h.points[3 * j + 4] - h.points[3 * j + 1];
      const dz = h.points[3 * j + 5] - h.points[3 * j + 2];
      total += Math.sqrt(dx * dx + dy * dy + dz * dz);
    }
    if (total - before <= 0) throw new HairstyleError(`Strand ${s} has zero length (all its points coincide)`);
  }
  return h;
}

/** h's strands, then G guides of p points each (guides: G * p * 3, guideUv: G * 2) flagged in
 * `guide`: a generation as Python's tress.runtime.generate.dense_and_guides lays it out (`tress generate
 * --with-guides`). h must have root uv. */
export function withGuides(h: Hairstyle, guides: Float32Array, guideUv: Float32Array, p: number): Hairstyle {
  const n = strandCount(h);
  const g = guideUv.length / 2;
  if (!h.rootUv || guides.length !== g * p * 3) {
    throw new HairstyleError(`Expected root uv and ${g} x ${p} x 3 guide coordinates, got ${guides.length}`);
  }
  const points = new Float32Array(h.points.length + guides.length);
  points.set(h.points);
  points.set(guides, h.points.length);
  const offsets = new Uint32Array(n + g + 1);
  offsets.set(h.offsets);
  for (let i = 1; i <= g; i++) offsets[n + i] = h.offsets[n] + i * p;
  const rootUv = new Float32Array(2 * (n + g));
  rootUv.set(h.rootUv);
  rootUv.set(guideUv, 2 * n);
  const guide = new Uint8Array(n + g).fill(1, n);
  return { points, offsets, rootUv, guide, dropped: h.dropped };
}
