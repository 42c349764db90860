// Text output for the writers: many small strings, encoded once.

/** UTF-8 bytes of the concatenated parts. */
export function encodeText(parts: string[]): Uint8Array {
  return new TextEncoder().encode(parts.join(''));
}
