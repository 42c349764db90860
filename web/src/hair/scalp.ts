// Where a point's root lies on the canonical scalp, and how much of the scalp a hairstyle's roots
// cover: training/tress/head/scalp.py ScalpMap.to_uv and align.py _coverage. The scalp map's rho^2
// table comes from head.json at every eighth polar knot (uv within 2.4e-3 of Python's full table
// on the scalp; the coverage cells are 0.125 wide).
import constants from './head.json';

const S = constants.scalp;
const [N_PHI, N_THETA] = S.q.shape;
const Q = decodeFloat32(S.q.base64);
const GRID = constants.align.coverage_grid;

/** uv of the point's direction from the cranium centre (ScalpMap.to_uv). */
export function toUv(x: number, y: number, z: number): [number, number] {
  const dx = x - S.centre[0];
  const dy = y - S.centre[1];
  const dz = z - S.centre[2];
  const norm = Math.max(Math.sqrt(dx * dx + dy * dy + dz * dz), 1e-300);
  const theta = Math.acos(Math.min(Math.max(dy / norm, -1), 1));
  const phi = Math.atan2(dz, dx);
  // ScalpMap._lookup: bilinear in the two phi columns either side and theta.
  const f = (phi - S.phi0) / ((2 * Math.PI) / N_PHI);
  const j = Math.floor(f);
  const j0 = ((j % N_PHI) + N_PHI) % N_PHI;
  const j1 = (j0 + 1) % N_PHI;
  const t = f - j;
  const g = Math.min(Math.max(theta / S.theta_step, 0), N_THETA - 1);
  const i0 = Math.min(Math.trunc(g), N_THETA - 2);
  const tau = g - i0;
  const at = (row: number, i: number): number => Q[row * N_THETA + i];
  const q = (1 - t) * ((1 - tau) * at(j0, i0) + tau * at(j0, i0 + 1)) + t * ((1 - tau) * at(j1, i0) + tau * at(j1, i0 + 1));
  const rho = Math.sqrt(q);
  return [S.origin[0] + S.scale * rho * Math.cos(phi), S.origin[1] + S.scale * rho * Math.sin(phi)];
}

/** Share of the scalp's uv cells (those at least half inside the hairline) holding one of the N * 2 root uv. */
export function coverage(rootUv: Float32Array): number {
  const held = new Uint8Array(GRID * GRID);
  for (let s = 0; s < rootUv.length; s += 2) {
    const i = Math.min(Math.max(Math.trunc(rootUv[s] * GRID), 0), GRID - 1);
    const j = Math.min(Math.max(Math.trunc(rootUv[s + 1] * GRID), 0), GRID - 1);
    held[j * GRID + i] = 1;
  }
  let cells = 0;
  let covered = 0;
  for (let j = 0; j < GRID; j++) {
    for (let i = 0; i < GRID; i++) {
      cells += S.cells[j][i];
      covered += S.cells[j][i] * held[j * GRID + i];
    }
  }
  return covered / cells;
}

function decodeFloat32(base64: string): Float32Array {
  const binary = atob(base64);
  const view = new DataView(new ArrayBuffer(binary.length));
  for (let k = 0; k < binary.length; k++) view.setUint8(k, binary.charCodeAt(k));
  return Float32Array.from({ length: binary.length / 4 }, (_, k) => view.getFloat32(4 * k, true));
}
