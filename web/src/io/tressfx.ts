// AMD TressFX 4 .tfx guide strands, read only; training/tress/formats/tressfx.py.
//
// Layout (GPUOpen-Effects/TressFX TressFXFileFormat.h, TressFXAsset::LoadHairData), little
// endian: f32 version; u32 numHairStrands; u32 numVerticesPerStrand; u32 offsetVertexPosition;
// u32 offsetStrandUV; u32 offsetVertexUV; u32 offsetStrandThickness; u32 offsetVertexColor;
// u32 reserved[32] (160 bytes). Offsets are bytes from the start of the file. Positions are
// float4 per vertex (xyz, w = 0 for pinned vertices), strand after strand. Only positions are
// read: TressFX strand UVs are texture coordinates of its scalp mesh, not Tress's scalp map.

import { assemble } from './assemble';
import { ByteReader } from './binary';
import type { Hairstyle } from './hairstyle';
import { pyFloatRepr } from './pytext';

const HEADER = 160;

/** The hairstyle in a .tfx file's bytes; `file` only names it in errors. */
export function readTressFx(bytes: Uint8Array, file: string): Hairstyle {
  const reader = new ByteReader(bytes, file);
  reader.require(HEADER, 'the header');
  const view = reader.view;
  const version = view.getFloat32(0, true);
  const n = view.getUint32(4, true);
  const k = view.getUint32(8, true);
  const at = view.getUint32(12, true);
  if (!(Number.isFinite(version) && version >= 4 && version < 5)) {
    reader.fail(`version ${pyFloatRepr(version)} is not a TressFX 4.x file`, 0);
  }
  if (k < 2) reader.fail(`${k} vertices per strand; at least 2 are needed`, 8);
  if (at < HEADER) reader.fail(`vertex positions at byte ${at} overlap the ${HEADER}-byte header`, 12);
  // BigInt: 16 n k reaches 2^68, and the reason quotes it.
  const need = 16n * BigInt(n) * BigInt(k);
  if (need > BigInt(bytes.length - at)) {
    reader.fail(`declared ${n} strands of ${k} vertices need ${need} bytes of positions at byte ${at} but the `
      + `file has ${Math.max(bytes.length - at, 0)} there`, 4);
  }
  const xyz = new Float32Array(3 * n * k);
  for (let v = 0; v < n * k; v++) {
    for (let c = 0; c < 3; c++) {
      const offset = at + 16 * v + 4 * c;
      xyz[3 * v + c] = view.getFloat32(offset, true);
      if (!Number.isFinite(xyz[3 * v + c])) {
        reader.fail(`non-finite coordinate ${pyFloatRepr(xyz[3 * v + c])} (vertex ${v}, axis ${'xyz'[c]})`, offset);
      }
    }
  }
  return assemble(file, xyz, new Uint32Array(n).fill(k));
}
