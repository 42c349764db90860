// The canonical head's signed distance (training/tress/head/sdf.py Head): a few ellipsoids, ear plates
// and a neck cylinder joined by polynomial smooth-min, with the parameters Python writes into
// head.json. The operations follow Python's in float64 and in its order, so field, sdf, normal and
// project are Python's to rounding: what conform.ts and the fit in align.ts evaluate, so the page
// aligns a file as `tress align` does (the package's head grid is 4 mm coarse and up to 1 mm off).
import constants from './head.json';

export type Vec3 = [number, number, number];

/** tress.head.sdf.Head's fields (dataclasses.asdict), metres and degrees. */
export type HeadParameters = typeof constants.head;

const EPS = 1e-6; // Head.field_and_gradient's central-difference step

export class Head {
  readonly p: HeadParameters;
  /** The cranium centre: where the scalp map's and the warp's rays start. */
  readonly crownCentre: Vec3;
  private readonly noseCos: number;
  private readonly noseSin: number;
  private readonly earCos: number;
  private readonly earSin: number;
  /** 1 / radii of the cranium, face, brow and nose ellipsoids (head/sdf.py _ellipsoid's ia, ib, ic). */
  private readonly inverse: Float64Array;
  private readonly neckMiddle: number;
  private readonly neckHalf: number;
  private readonly scratch = new Float64Array(3);

  constructor(p: HeadParameters) {
    this.p = p;
    this.crownCentre = [p.x_c, p.cranium_centre[0], p.cranium_centre[1]];
    this.noseCos = Math.cos(radians(p.nose_pitch));
    this.noseSin = Math.sin(radians(p.nose_pitch));
    this.earCos = Math.cos(radians(-p.ear_yaw));
    this.earSin = Math.sin(radians(-p.ear_yaw));
    this.inverse = Float64Array.from([...p.cranium_radii, ...p.face_radii, ...p.brow_radii, ...p.nose_radii], (r) => 1 / r);
    this.neckMiddle = 0.5 * (p.neck_y[0] + p.neck_y[1]);
    this.neckHalf = 0.5 * (p.neck_y[1] - p.neck_y[0]);
  }

  /** Head.field: the cheap implicit, zero on the surface, negative inside, roughly metres. */
  field(px: number, py: number, pz: number): number {
    const p = this.p;
    const x = px - p.x_c;
    const ax = Math.abs(x);
    const cranium = ellipsoid(x, py - p.cranium_centre[0], pz - p.cranium_centre[1], this.inverse, 0);
    const face = ellipsoid(x, py - p.face_centre[0], pz - p.face_centre[1], this.inverse, 3);
    const brow = ellipsoid(x, py - p.brow_centre[0], pz - p.brow_centre[1], this.inverse, 6);
    const ex = ax - p.eye_centre[0];
    const ey = py - p.eye_centre[1];
    const ez = pz - p.eye_centre[2];
    const eyes = Math.sqrt(ex * ex + ey * ey + ez * ez) - p.eye_radius;
    const a = py - p.nose_centre[0];
    const b = pz - p.nose_centre[1];
    const nose = ellipsoid(x, this.noseCos * a + this.noseSin * b, this.noseCos * b - this.noseSin * a, this.inverse, 9);
    let f = smin(cranium, face, p.face_blend);
    f = smin(f, brow, p.brow_blend);
    f = -smin(-f, eyes, p.eye_blend); // smax(f, -eyes)
    f = smin(f, nose, p.nose_blend);
    f = smin(f, this.ears(ax, py, pz), p.ear_blend);
    const neck = cappedCylinder(x, py - this.neckMiddle, pz - p.neck_axis_z, p.neck_radius, this.neckHalf);
    return smin(f, neck, p.neck_blend);
  }

  /** Head.field_and_gradient: the field, and its central-difference gradient into `g`. */
  fieldAndGradient(x: number, y: number, z: number, g: Float64Array): number {
    g[0] = (this.field(x + EPS, y, z) - this.field(x - EPS, y, z)) / (2 * EPS);
    g[1] = (this.field(x, y + EPS, z) - this.field(x, y - EPS, z)) / (2 * EPS);
    g[2] = (this.field(x, y, z + EPS) - this.field(x, y, z - EPS)) / (2 * EPS);
    return this.field(x, y, z);
  }

  /** Head.sdf: signed distance along the gradient line, metres, negative inside. */
  sdf(x: number, y: number, z: number): number {
    const n = this.scratch;
    const f = this.fieldAndGradient(x, y, z, n);
    return this.lineDistance(x, y, z, f, n, 2).s;
  }

  /** Head.normal: the unit outward normal into `out`. */
  normal(x: number, y: number, z: number, out: Float64Array): void {
    this.fieldAndGradient(x, y, z, out);
    const norm = Math.max(length(out), 1e-12);
    out[0] /= norm;
    out[1] /= norm;
    out[2] /= norm;
  }

  /** Head.project: the surface point of (x, y, z) down its gradient lines, |field| < 1e-12. */
  project(x: number, y: number, z: number, maxIterations = 10): Vec3 {
    const q: Vec3 = [x, y, z];
    const n = this.scratch;
    for (let k = 0; k < maxIterations; k++) {
      const f = this.fieldAndGradient(q[0], q[1], q[2], n);
      const { s, landed } = this.lineDistance(q[0], q[1], q[2], f, n, 4);
      for (let a = 0; a < 3; a++) q[a] -= s * n[a];
      if (Math.abs(landed) <= 1e-12) break;
    }
    return q;
  }

  /**
   * Head._line_distance: the distance s along the unit gradient from p to the zero set, the
   * field where that lands; `g` (the gradient) is normalised in place.
   */
  private lineDistance(x: number, y: number, z: number, f: number, g: Float64Array, secantSteps: number): { s: number; landed: number } {
    const norm = Math.max(length(g), 1e-12);
    g[0] /= norm;
    g[1] /= norm;
    g[2] /= norm;
    const along = (s: number): number => this.field(x - s * g[0], y - s * g[1], z - s * g[2]);
    let s0 = 0;
    let f0 = f;
    let s1 = f / norm;
    let f1 = along(s1);
    for (let k = 0; k < secantSteps; k++) {
      const slope = f1 - f0;
      const s2 = Math.abs(slope) > 1e-15 ? s1 - (f1 * (s1 - s0)) / slope : s1;
      const f2 = along(s2);
      // A step is kept only where it lands closer to the surface (far away the line can miss).
      if (Math.abs(f2) < Math.abs(f1)) {
        s0 = s1;
        f0 = f1;
        s1 = s2;
        f1 = f2;
      }
    }
    return { s: s1, landed: f1 };
  }

  /** Head._ears on ax = |x - x_c|: the nearer ear plate's exact distance. */
  private ears(ax: number, y: number, z: number): number {
    const p = this.p;
    const a = ax - p.ear_centre[0];
    const b = z - p.ear_centre[2];
    return plate(this.earCos * a + this.earSin * b, y - p.ear_centre[1], this.earCos * b - this.earSin * a,
      p.ear_size, p.ear_corner, p.ear_thickness);
  }
}

export const CANONICAL_HEAD = new Head(constants.head);

/** numpy.linalg.norm's order of operations (Math.hypot rounds differently). */
export function length(v: ArrayLike<number>): number {
  return Math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

function radians(degrees: number): number {
  return (degrees * Math.PI) / 180;
}

/** Inigo Quilez's near-exact ellipsoid distance k0 (k0 - 1) / k1 (head/sdf.py _ellipsoid), 1 / radii at inverse[at..at + 2]. */
function ellipsoid(x: number, y: number, z: number, inverse: Float64Array, at: number): number {
  const ia = inverse[at];
  const ib = inverse[at + 1];
  const ic = inverse[at + 2];
  let u = x * ia;
  let v = y * ib;
  let w = z * ic;
  const k0 = Math.sqrt(u * u + v * v + w * w);
  u *= ia;
  v *= ib;
  w *= ic;
  const k1 = Math.sqrt(u * u + v * v + w * w);
  return (k0 * (k0 - 1)) / Math.max(k1, 1e-12);
}

/** Exact distance to a rounded plate normal to x (head/sdf.py _plate). */
function plate(x: number, y: number, z: number, halfSize: number[], corner: number, thickness: number): number {
  const ey = Math.abs(y) - (halfSize[0] - corner);
  const ez = Math.abs(z) - (halfSize[1] - corner);
  const inPlane = hypot(Math.max(ey, 0), Math.max(ez, 0)) + Math.min(Math.max(ey, ez), 0) - corner;
  return hypot(Math.max(inPlane, 0), x) - thickness;
}

/** Exact distance to a cylinder along y with flat ends (head/sdf.py _capped_cylinder). */
function cappedCylinder(x: number, y: number, z: number, radius: number, halfHeight: number): number {
  const dr = hypot(x, z) - radius;
  const dy = Math.abs(y) - halfHeight;
  return Math.min(Math.max(dr, dy), 0) + hypot(Math.max(dr, 0), Math.max(dy, 0));
}

/** numpy.hypot to an ulp or so; Math.hypot takes any number of arguments and is many times slower. */
function hypot(a: number, b: number): number {
  return Math.sqrt(a * a + b * b);
}

/** Polynomial smooth minimum: a fillet of width k where the surfaces meet. */
function smin(a: number, b: number, k: number): number {
  const h = Math.max(k - Math.abs(a - b), 0);
  return Math.min(a, b) - h * h * (0.25 / k);
}
