// The stats line under the view: what is drawn, on which backend, and where the time went.

/** e.g. "10,000 strands · 1,000,000 points · WASM, 4 threads · guide_field 80 ms · ... · total 1.2 s" */
export function formatStats(strands: number, points: number, backend: string, timings: Record<string, number>): string {
  const parts = [`${count(strands)} strands`, `${count(points)} points`];
  if (backend !== '') parts.push(backend);
  for (const [stage, ms] of Object.entries(timings)) if (stage !== 'total') parts.push(`${stage} ${duration(ms)}`);
  if (timings.total !== undefined) parts.push(`total ${duration(timings.total)}`);
  return parts.join(' · ');
}

function count(n: number): string {
  return n.toLocaleString('en-US');
}

function duration(ms: number): string {
  return ms >= 1000 ? `${(ms / 1000).toFixed(2)} s` : `${Math.round(ms)} ms`;
}
