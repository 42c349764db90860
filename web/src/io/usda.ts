// USD ASCII (.usda) BasisCurves for Unreal Engine's groom importer, write only;
// training/tress/formats/usda.py, where the layout and Unreal's reading of it are explained.
//
// One Xform "Groom" with the "GroomAPI" applied schema and under it one BasisCurves "Strands":
// linear, nonperiodic, curveVertexCounts, points, per-vertex widths (the strand width repeated,
// else defaultWidth), and, when the hairstyle has them, per-curve primvars:groom_guide (int)
// and primvars:groom_root_uv (float2). The stage is upAxis "Y", metersPerUnit 1.

import { DEFAULT_WIDTH, type Hairstyle, pointCount, strandCount } from './hairstyle';
import { formatG } from './printf';
import { encodeText } from './text';


/** The .usda bytes of a valid hairstyle (metres, +Y up: align it first).
 *
 * defaultWidth: every strand's width when the hairstyle has none (stored as float32, as Python
 * does). */
export function writeUsda(h: Hairstyle, defaultWidth = DEFAULT_WIDTH): Uint8Array {
  const n = strandCount(h);
  const p = pointCount(h);
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  const points: string[] = [];
  const widths: string[] = [];
  const counts: number[] = [];
  for (let i = 0; i < p; i++) {
    const xyz = h.points.subarray(3 * i, 3 * i + 3);
    xyz.forEach((v, c) => { lo[c] = Math.min(lo[c], v); hi[c] = Math.max(hi[c], v); });
    points.push(tuple(xyz));
  }
  for (let s = 0; s < n; s++) {
    const count = h.offsets[s + 1] - h.offsets[s];
    counts.push(count);
    const width = formatG(h.width ? h.width[s] : Math.fround(defaultWidth), 9);
    for (let q = 0; q < count; q++) widths.push(width);
  }
  const out = [
    '#usda 1.0\n(\n'
    + '    defaultPrim = "Groom"\n'
    + '    metersPerUnit = 1\n'
    + '    upAxis = "Y"\n'
    + '    doc = "Written by Tress"\n'
    + ')\n\n'
    + 'def Xform "Groom" (\n    prepend apiSchemas = ["GroomAPI"]\n)\n{\n'
    + '    def BasisCurves "Strands"\n    {\n'
    + '        uniform token type = "linear"\n'
    + '        uniform token wrap = "nonperiodic"\n',
    `        float3[] extent = [${tuple(lo)}, ${tuple(hi)}]\n`,
    `        int[] curveVertexCounts = [${counts.join(', ')}]\n`,
    `        point3f[] points = [${points.join(', ')}]\n`,
    `        float[] widths = [${widths.join(', ')}] (\n            interpolation = "vertex"\n        )\n`,
  ];
  if (h.guide) {
    out.push(`        int[] primvars:groom_guide = [${Array.from(h.guide, (g) => (g ? 1 : 0)).join(', ')}] (\n`
      + '            interpolation = "uniform"\n        )\n');
  }
  if (h.rootUv) {
    const uv: string[] = [];
    for (let s = 0; s < n; s++) uv.push(tuple(h.rootUv.subarray(2 * s, 2 * s + 2)));
    out.push(`        float2[] primvars:groom_root_uv = [${uv.join(', ')}] (\n`
      + '            interpolation = "uniform"\n        )\n');
  }
  out.push('    }\n}\n');
  return encodeText(out);
}

function tuple(values: ArrayLike<number>): string {
  return `(${Array.from(values, (v) => formatG(v, 9)).join(', ')})`;
}
