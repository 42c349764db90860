// An order of n items in which every prefix is spread evenly over all of them (the bit-reversal,
// or van der Corput, order): the first tenth of a hairstyle's strands in this order covers the
// whole scalp, whatever order its file listed them in (a scan line, a region at a time).

/** 0..n-1, each once, such that any first m of them lie about n / m apart. */
export function spreadOrder(n: number): Uint32Array {
  if (!Number.isInteger(n) || n < 0) throw new RangeError(`spreadOrder: n must be a non-negative integer, got ${n}`);
  const order = new Uint32Array(n);
  let bits = 0;
  while (2 ** bits < n) bits++;
  let k = 0;
  for (let i = 0; k < n; i++) {
    let reversed = 0;
    for (let b = 0, v = i; b < bits; b++, v >>>= 1) reversed = (reversed << 1) | (v & 1);
    if (reversed < n) order[k++] = reversed;
  }
  return order;
}
