// Text output for the writers: many small strings written straight into UTF-8 bytes. Holding
// millions of numbers as strings for one join at the end costs more in garbage collection than
// formatting them does.

export class TextBytes {
  private buffer = new Uint8Array(1 << 16);
  private length = 0;
  private readonly encoder = new TextEncoder();

  add(text: string): this {
    // UTF-8 takes at most 3 bytes per UTF-16 code unit.
    const most = 3 * text.length;
    if (this.length + most > this.buffer.length) {
      const grown = new Uint8Array(Math.max(2 * this.buffer.length, this.length + most));
      grown.set(this.buffer.subarray(0, this.length));
      this.buffer = grown;
    }
    this.length += this.encoder.encodeInto(text, this.buffer.subarray(this.length)).written;
    return this;
  }

  /** The bytes written so far, in a buffer of their own. */
  bytes(): Uint8Array {
    return this.buffer.slice(0, this.length);
  }
}

/** A writer's progress over `total` points written, reported to `report` (0..1) every STEP. */
export class WriteProgress {
  private static readonly STEP = 1 << 16;
  private done = 0;
  private next = WriteProgress.STEP;

  constructor(private readonly total: number, private readonly report?: (fraction: number) => void) {}

  add(points: number): void {
    this.done += points;
    if (this.report === undefined || this.done < this.next) return;
    this.next = this.done + WriteProgress.STEP;
    this.report(Math.min(this.done / this.total, 1));
  }
}
