import { describe, expect, test } from 'vitest';
import { spreadOrder } from '../../web/src/render/spreadOrder';

describe('spreadOrder', () => {
  test.each([0, 1, 2, 7, 8, 1000, 10_000])('is a permutation of 0..%i-1', (n) => {
    const order = spreadOrder(n);
    expect(order.length).toBe(n);
    expect([...order].sort((a, b) => a - b)).toEqual([...Array(n).keys()]);
  });

  test('every prefix covers the whole range evenly', () => {
    const n = 10_000;
    const order = spreadOrder(n);
    for (const m of [10, 100, 333, 1000]) {
      // Each of m equal bins of 0..n holds at most 2 of the first m items (bit reversal: about one each).
      const bins = new Array<number>(m).fill(0);
      for (let j = 0; j < m; j++) bins[Math.floor((order[j] * m) / n)]++;
      expect(Math.max(...bins), `the first ${m}`).toBeLessThanOrEqual(2);
      expect(bins.filter((b) => b === 0).length, `empty bins of the first ${m}`).toBeLessThanOrEqual(m / 2);
    }
  });

  test('refuses a count that is not a non-negative integer', () => {
    expect(() => spreadOrder(-1)).toThrow(/non-negative integer, got -1/);
    expect(() => spreadOrder(2.5)).toThrow(/got 2.5/);
  });
});
