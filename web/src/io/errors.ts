// The one error every hairstyle reader and writer throws for a file it cannot handle, with the
// fields and message of Python's tress.formats.FormatError, so both sides report alike.

/** Where `FormatError.offset` points: a byte offset (binary content) or a 1-based line (text). */
export type Unit = 'byte' | 'line';

/** A malformed file, or a hairstyle a format cannot hold.
 *
 * The message reads `<file>: <unit> <offset>: <reason>`, or `<file>: <reason>` when `offset` is
 * null (no single place is to blame, e.g. a file whose strands are all single-point). */
export class FormatError extends Error {
  readonly file: string;
  readonly offset: number | null;
  readonly reason: string;
  readonly unit: Unit;

  constructor(file: string, offset: number | null, reason: string, unit: Unit = 'byte') {
    super(`${file}:${offset === null ? '' : ` ${unit} ${offset}:`} ${reason}`);
    this.name = 'FormatError';
    this.file = file;
    this.offset = offset;
    this.reason = reason;
    this.unit = unit;
  }
}
