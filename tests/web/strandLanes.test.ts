// StrandLanes (web/src/worker/StrandLanes.ts) on stand-in workers: chunks run in their lanes, and
// a lane that cannot start or dies hands its chunks, waiting or later, to a live lane or to the
// main runner, so no run waits on a dead worker.
import { describe, expect, test } from 'vitest';
import type { StrandLaneReply, StrandLaneRequest } from '../../web/src/worker/messages';
import type { Float32Tensor, GraphRunner } from '../../web/src/worker/pipeline';
import { StrandLanes } from '../../web/src/worker/StrandLanes';

type Outputs = Record<string, Float32Tensor>;
type Run = Extract<StrandLaneRequest, { type: 'run' }>;

/** A lane that answers each run with its feeds times `factor`, when told to. */
class FakeLane extends EventTarget {
  readonly runs: Run[] = [];
  terminated = false;

  constructor(readonly factor: number) {
    super();
  }

  postMessage(request: StrandLaneRequest): void {
    if (request.type === 'run') this.runs.push(request);
  }

  terminate(): void {
    this.terminated = true;
  }

  answerAll(): void {
    for (const run of this.runs.splice(0)) this.reply({ type: 'result', id: run.id, outputs: scaled(run.feeds, this.factor) });
  }

  reply(reply: StrandLaneReply): void {
    this.dispatchEvent(new MessageEvent('message', { data: reply }));
  }

  crash(message: string): void {
    const event = new Event('error') as Event & { message: string };
    event.message = message;
    this.dispatchEvent(event);
  }
}

function scaled(feeds: Outputs, factor: number): Outputs {
  return Object.fromEntries(Object.entries(feeds).map(([k, t]) => [k, { data: t.data.map((v) => v * factor), dims: t.dims }]));
}

const MAIN_FACTOR = 10;

function lanes(count: number): { lanes: StrandLanes; fakes: FakeLane[]; mainRuns: string[] } {
  const fakes: FakeLane[] = [];
  const mainRuns: string[] = [];
  const main: GraphRunner = {
    run: async (graph, feeds) => {
      mainRuns.push(graph);
      return scaled(feeds, MAIN_FACTOR);
    },
  };
  const graph = { bytes: new Uint8Array(4), file: 'g.onnx' };
  const make = (i: number): Worker => {
    fakes.push(new FakeLane(i + 1));
    return fakes[i] as unknown as Worker;
  };
  return { lanes: new StrandLanes(main, count, { densify: graph, curl_curves: graph }, make), fakes, mainRuns };
}

const feeds = (v: number): Outputs => ({ x: { data: new Float32Array([v]), dims: [1] } });
const value = async (p: Promise<Outputs>): Promise<number> => (await p).x.data[0];

describe('StrandLanes', () => {
  test('runs the strand graphs in the lane asked for and the others on the main runner', async () => {
    const { lanes: l, fakes, mainRuns } = lanes(2);
    const a = l.run('densify', feeds(1), 0);
    const b = l.run('curl_curves', feeds(1), 1);
    const c = l.run('guide_field', feeds(1), 1);
    expect(fakes.map((f) => f.runs.length)).toEqual([1, 1]);
    fakes.forEach((f) => f.answerAll());
    expect([await value(a), await value(b), await value(c)]).toEqual([1, 2, MAIN_FACTOR]);
    expect(mainRuns).toEqual(['guide_field']);
  });

  test('a lane that cannot start hands its waiting chunks and later ones to a live lane', async () => {
    const { lanes: l, fakes } = lanes(2);
    const waiting = l.run('densify', feeds(1), 0);
    fakes[0].reply({ type: 'failed', message: 'a strand lane could not start: no wasm' });
    const later = l.run('densify', feeds(1), 0);
    expect(fakes[0].terminated).toBe(true);
    expect(fakes[1].runs).toHaveLength(2);
    fakes[1].answerAll();
    expect([await value(waiting), await value(later)]).toEqual([2, 2]);
    expect(l.closed).toEqual(['a strand lane could not start: no wasm']);
  });

  test('when every lane has failed, the chunks run on the main runner instead of waiting', async () => {
    const { lanes: l, fakes, mainRuns } = lanes(2);
    const waiting = [l.run('densify', feeds(1), 0), l.run('curl_curves', feeds(1), 1)];
    fakes[0].crash('script error');
    fakes[1].crash('');
    expect(await Promise.all(waiting.map(value))).toEqual([MAIN_FACTOR, MAIN_FACTOR]);
    expect(await value(l.run('densify', feeds(2), 1))).toBe(2 * MAIN_FACTOR);
    // Lane 0's chunk went to lane 1 and, when that failed too, after lane 1's own.
    expect(mainRuns).toEqual(['curl_curves', 'densify', 'densify']);
    expect(l.closed).toEqual(['lane 0 failed: script error', 'lane 1 failed: its script could not be loaded']);
  });

  test('a graph error in a live lane rejects that run only, and the lane stays', async () => {
    const { lanes: l, fakes } = lanes(1);
    const bad = l.run('densify', feeds(1), 0);
    fakes[0].reply({ type: 'error', id: fakes[0].runs[0].id, message: 'input x has the wrong shape' });
    await expect(bad).rejects.toThrow('input x has the wrong shape');
    const good = l.run('densify', feeds(3), 0);
    fakes[0].answerAll();
    expect(await value(good)).toBe(3);
    expect(l.closed).toEqual([]);
  });

  test('dispose stops the workers and rejects what waits on them', async () => {
    const { lanes: l, fakes } = lanes(2);
    const waiting = l.run('densify', feeds(1), 1);
    l.dispose();
    await expect(waiting).rejects.toThrow('The strand workers were stopped');
    expect(fakes.every((f) => f.terminated)).toBe(true);
  });
});
