// USD ASCII (.usda) grooms for Unreal Engine's groom importer, Blender and usd-core, write only;
// training/tress/formats/usda.py, where the layout and Unreal's reading of it are explained.
//
// One Xform "Groom" with the "GroomAPI" applied schema and under it a BasisCurves "Strands" with
// the dense strands and, when the hairstyle flags guides, a BasisCurves "Guides" with those:
// linear, nonperiodic, curveVertexCounts, points, per-vertex widths tapering from the strand's
// width (else defaultWidth) at the root to TIP_WIDTH of it at the tip, and per curve (uniform)
// primvars groom_id (the hairstyle index), groom_guide, groom_root_uv (when the hairstyle has
// them) and, on the dense curves, groom_closest_guides / groom_guide_weights (closestGuides.ts:
// `closest` where given, a generated hairstyle's blend weights; else the rule from the roots).
// The stage is upAxis "Y", metersPerUnit 1.

import { type ClosestGuides, closestGuides, K } from './closestGuides';
import { FormatError } from './errors';
import constants from '../constants.json';
import { DEFAULT_WIDTH, type Hairstyle, strandCount } from './hairstyle';
import { formatG, formatPoint } from './printf';
import { TextBytes, WriteProgress } from './text';

/** Tip width over root width: hair thins towards its tip (Python's, constants.json). */
export const TIP_WIDTH = constants.files.tip_width;

/** The .usda bytes of a valid hairstyle (metres, +Y up: align it first).
 *
 * defaultWidth: every strand's width when the hairstyle has none (stored as float32, as Python
 * does). closest: the dense strands' closest guides (a generated hairstyle's, fromBlend); null:
 * closestGuides' rule. `file` names the file in errors. progress: the share written so far
 * (WriteProgress; each point counts twice, its position and its width). */
export function writeUsda(h: Hairstyle, defaultWidth = DEFAULT_WIDTH, closest: ClosestGuides | null = null,
  file = 'hairstyle.usda', progress?: (fraction: number) => void): Uint8Array {
  const n = strandCount(h);
  const near = closest === null ? closestGuides(h) : checked(closest, h, file);
  const header = '#usda 1.0\n(\n'
    + '    defaultPrim = "Groom"\n'
    + '    metersPerUnit = 1\n'
    + '    upAxis = "Y"\n'
    + '    doc = "Written by Tress"\n'
    + ')\n\n'
    + 'def Xform "Groom" (\n    prepend apiSchemas = ["GroomAPI"]\n)\n{\n';
  const width = (s: number): number => (h.width ? h.width[s] : Math.fround(defaultWidth));
  const out = new TextBytes().add(header);
  const written = new WriteProgress(2 * h.offsets[n], progress);
  if (near === null) {
    curves(out, written, 'Strands', h, Array.from({ length: n }, (_, s) => s), width, null);
  } else {
    const guides: number[] = [];
    for (let s = 0; s < n; s++) if (h.guide?.[s]) guides.push(s);
    // `tress guides` writes guides alone
    if (near.strand.length > 0) {
      curves(out, written, 'Strands', h, Array.from(near.strand), width, near);
      out.add('\n');
    }
    curves(out, written, 'Guides', h, guides, width, null);
  }
  return out.add('}\n').bytes();
}

/** `closest`, after checking it describes this hairstyle's strands and guides (Python's messages). */
function checked(closest: ClosestGuides, h: Hairstyle, file: string): ClosestGuides {
  const n = strandCount(h);
  const flags = h.guide;
  if (!flags || !flags.some((g) => g !== 0)) {
    throw new FormatError(file, null, 'closest guides were given for a hairstyle without guide strands');
  }
  const dense: number[] = [];
  for (let s = 0; s < n; s++) if (!flags[s]) dense.push(s);
  if (closest.strand.length !== dense.length || dense.some((s, m) => closest.strand[m] !== s)) {
    throw new FormatError(file, null, 'closest guides must list every dense (not guide) strand, in order');
  }
  const m = dense.length;
  if (closest.guides.length !== K * m || closest.weights.length !== K * m) {
    throw new FormatError(file, null, `Expected closest guides and weights of shape (${m}, ${K}), got `
      + `${closest.guides.length} and ${closest.weights.length} values`);
  }
  if (closest.guides.some((g) => g >= n || !flags[g])) {
    throw new FormatError(file, null, 'closest guides must be indices of guide strands');
  }
  return closest;
}

/** One BasisCurves of the strands at `index` onto `out`; `near` for dense strands. */
function curves(out: TextBytes, written: WriteProgress, name: string, h: Hairstyle, index: number[],
  width: (s: number) => number, near: ClosestGuides | null): void {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  const counts: number[] = [];
  for (const s of index) {
    counts.push(h.offsets[s + 1] - h.offsets[s]);
    for (let i = 3 * h.offsets[s]; i < 3 * h.offsets[s + 1]; i += 3) {
      for (let c = 0; c < 3; c++) {
        lo[c] = Math.min(lo[c], h.points[i + c]);
        hi[c] = Math.max(hi[c], h.points[i + c]);
      }
    }
  }
  out.add(`    def BasisCurves "${name}"\n    {\n`
    + '        uniform token type = "linear"\n'
    + '        uniform token wrap = "nonperiodic"\n'
    + `        float3[] extent = [${tuple(lo)}, ${tuple(hi)}]\n`
    + `        int[] curveVertexCounts = [${counts.join(', ')}]\n`
    + '        point3f[] points = [');
  let first = true;
  for (const s of index) {
    for (let i = h.offsets[s]; i < h.offsets[s + 1]; i++) {
      out.add(`${first ? '' : ', '}(${formatPoint(h.points, i, ', ')})`);
      first = false;
    }
    written.add(h.offsets[s + 1] - h.offsets[s]);
  }
  out.add(']\n        float[] widths = [');
  first = true;
  for (const s of index) {
    const count = h.offsets[s + 1] - h.offsets[s];
    const w = width(s);
    for (let q = 0; q < count; q++) {
      out.add(`${first ? '' : ', '}${formatG(Math.fround(w * (1 - (1 - TIP_WIDTH) * (q / (count - 1)))), 9)}`);
      first = false;
    }
    written.add(count);
  }
  out.add('] (\n            interpolation = "vertex"\n        )\n');
  out.add(uniform('int[]', 'groom_id', index.map(String)));
  if (h.guide) out.add(uniform('int[]', 'groom_guide', index.map((s) => (h.guide?.[s] ? '1' : '0'))));
  if (h.rootUv) {
    const uv = h.rootUv;
    out.add(uniform('float2[]', 'groom_root_uv', index.map((s) => tuple(uv.subarray(2 * s, 2 * s + 2)))));
  }
  if (near) {
    const triplets = (values: ArrayLike<number>): string[] => Array.from(near.strand, (_, m) => tuple(Array.from({ length: K }, (_, q) => values[K * m + q])));
    out.add(uniform('float3[]', 'groom_closest_guides', triplets(near.guides)));
    out.add(uniform('float3[]', 'groom_guide_weights', triplets(near.weights)));
  }
  out.add('    }\n');
}

function uniform(kind: string, name: string, values: string[]): string {
  return `        ${kind} primvars:${name} = [${values.join(', ')}] (\n            interpolation = "uniform"\n        )\n`;
}

function tuple(values: ArrayLike<number>): string {
  return `(${Array.from(values, (v) => formatG(v, 9)).join(', ')})`;
}
