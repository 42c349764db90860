// Strands from polyline edges, shared by the OBJ and PLY readers.

/** Edges joined into strands: index (P) vertex of every strand point, strand after strand;
 * counts (N) points per strand. */
export interface Chains {
  index: Uint32Array;
  counts: Uint32Array;
}

/** Join edges a[i] -> b[i] (vertex indices), in file order, into strands.
 *
 * An edge whose first vertex is the previous edge's last vertex continues the strand; any other
 * edge starts a new one. This is how the writers lay strands out (OBJ `l a b` pairs, PLY edge
 * lists from Blender and Tress), root to tip. */
export function chainEdges(a: ArrayLike<number>, b: ArrayLike<number>): Chains {
  const first: number[] = [];
  for (let i = 0; i < a.length; i++) if (i === 0 || a[i] !== b[i - 1]) first.push(i);
  const index = new Uint32Array(a.length + first.length);
  const counts = new Uint32Array(first.length);
  let at = 0;
  first.forEach((start, s) => {
    const end = s + 1 < first.length ? first[s + 1] : a.length;
    index[at++] = a[start];
    for (let i = start; i < end; i++) index[at++] = b[i];
    counts[s] = end - start + 1;
  });
  return { index, counts };
}
