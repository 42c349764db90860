// Hairstyle files by extension, as Python's tress.formats.read / write choose them
// (docs/formats.md). Readers keep a file's own units and frame; malformed content throws
// FormatError naming the file, the byte offset (binary) or line (text) and the reason.
// Python's .npz (Tress's own archive) is not here: it would need a zip reader.

import { readCt2Hair } from './ct2hair';
import { readCyHair, writeCyHair } from './cyhair';
import { FormatError } from './errors';
import type { ClosestGuides } from './closestGuides';
import { DEFAULT_WIDTH, type Hairstyle, validate } from './hairstyle';
import { readObj, writeObj } from './obj';
import { readPly, writePly } from './ply';
import { pyStrRepr } from './pytext';
import { readTressFx } from './tressfx';
import { readUsc, writeUsc } from './usc';
import { writeUsda } from './usda';

export interface ReadOptions {
  /** .ply vertex-only files: points per strand (default 100 when the count allows). */
  pointsPerStrand?: number;
}

export interface WriteOptions {
  /** .ply: ascii text instead of binary little endian. */
  ascii?: boolean;
  /** .usda: the width of every strand when the hairstyle has none (metres). */
  defaultWidth?: number;
  /** .usda: the dense strands' closest guides (a generated hairstyle's, closestGuides.ts fromBlend);
   * without, the rule from the roots. */
  closest?: ClosestGuides;
  /** Called with the share of the work done (0..1) as the text writers (.usda, .obj, ASCII .ply)
   * go; the binary ones are done before a progress line would show. */
  progress?: (fraction: number) => void;
}

type Reader = (bytes: Uint8Array, file: string, options: ReadOptions) => Hairstyle;
type Writer = (h: Hairstyle, file: string, options: WriteOptions) => Uint8Array;

const READERS = new Map<string, Reader>([
  ['.data', readUsc],
  ['.hair', readCyHair],
  ['.obj', readObj],
  ['.ply', (bytes, file, options) => readPly(bytes, file, options.pointsPerStrand)],
  ['.bin', readCt2Hair],
  ['.tfx', readTressFx],
]);
const WRITERS = new Map<string, Writer>([
  ['.data', writeUsc],
  ['.hair', writeCyHair],
  ['.obj', (h, _file, options) => writeObj(h, options.progress)],
  ['.ply', (h, _file, options) => writePly(h, options.ascii ?? false, options.progress)],
  ['.usda', (h, file, options) => writeUsda(h, options.defaultWidth ?? DEFAULT_WIDTH, options.closest ?? null, file,
    options.progress)],
]);

/** The written formats that flag guide strands: the page saves its guides in them. */
export const GUIDE_FORMATS: ReadonlySet<string> = new Set(['.usda']);

export const READ_FORMATS: readonly string[] = [...READERS.keys()];
export const WRITE_FORMATS: readonly string[] = [...WRITERS.keys()];

/** The validated hairstyle in a file's bytes, the reader chosen by the extension of `name`
 * (case-insensitive), which also names the file in errors. */
export function readHairstyle(name: string, bytes: Uint8Array, options: ReadOptions = {}): Hairstyle {
  const extension = suffix(name);
  const reader = READERS.get(extension.toLowerCase());
  if (!reader) {
    throw new FormatError(name, null, `cannot read ${pyStrRepr(extension)} files; readable: ${READ_FORMATS.join(', ')}`);
  }
  return reader(bytes, name, options);
}

/** The bytes of a valid hairstyle in the format of `name`'s extension.
 *
 * Throws HairstyleError for an invalid hairstyle, FormatError for one the format cannot hold. */
export function writeHairstyle(name: string, h: Hairstyle, options: WriteOptions = {}): Uint8Array {
  const extension = suffix(name);
  const writer = WRITERS.get(extension.toLowerCase());
  if (!writer) {
    throw new FormatError(name, null, `cannot write ${pyStrRepr(extension)} files; writable: ${WRITE_FORMATS.join(', ')}`);
  }
  return writer(validate(h), name, options);
}

/** Python's PurePosixPath(name).suffix: ".gz" of "a.tar.gz", "" of ".hair" or "a.". */
function suffix(name: string): string {
  const base = name.slice(name.lastIndexOf('/') + 1);
  const dot = base.lastIndexOf('.');
  return dot > 0 && dot < base.length - 1 ? base.slice(dot) : '';
}
