// WorkerCalls (web/src/worker/WorkerCalls.ts) on a stand-in worker: replies by id, error replies,
// progress replies, and a failed worker replaced by a new one for the next request.
import { describe, expect, test } from 'vitest';
import { WorkerCalls } from '../../web/src/worker/WorkerCalls';

type Request = { id: number; value: number };
type Reply = { id: number; type: 'done'; value: number } | { id: number; type: 'error'; message: string }
  | { id: number; type: 'progress'; fraction: number };

/** Answers each request when told to, as a worker would. */
class FakeWorker extends EventTarget {
  readonly received: Request[] = [];
  terminated = false;

  postMessage(request: Request): void {
    this.received.push(request);
  }

  terminate(): void {
    this.terminated = true;
  }

  answer(reply: Reply): void {
    this.dispatchEvent(new MessageEvent('message', { data: reply }));
  }

  fail(message: string): void {
    const event = new Event('error') as Event & { message: string };
    event.message = message;
    this.dispatchEvent(event);
  }
}

function calls(): { calls: WorkerCalls<Request, Reply>; workers: FakeWorker[] } {
  const workers: FakeWorker[] = [];
  const make = (): Worker => {
    workers.push(new FakeWorker());
    return workers.at(-1) as unknown as Worker;
  };
  return { calls: new WorkerCalls<Request, Reply>(make, 'The test worker'), workers };
}

describe('WorkerCalls', () => {
  test('starts the worker with the first request and resolves each request with its own reply', async () => {
    const { calls: c, workers } = calls();
    expect(workers).toHaveLength(0);
    const first = c.call({ value: 1 });
    const second = c.call({ value: 2 });
    expect(workers).toHaveLength(1);
    const [a, b] = workers[0].received;
    workers[0].answer({ id: b.id, type: 'done', value: 20 });
    workers[0].answer({ id: a.id, type: 'done', value: 10 });
    await expect(first).resolves.toEqual({ id: a.id, type: 'done', value: 10 });
    await expect(second).resolves.toEqual({ id: b.id, type: 'done', value: 20 });
  });

  test('progress replies reach the request\'s callback and leave it waiting for its answer', async () => {
    const { calls: c, workers } = calls();
    const heard: number[] = [];
    let settled = false;
    const call = c.call({ value: 1 }, [], (fraction) => heard.push(fraction)).finally(() => { settled = true; });
    const { id } = workers[0].received[0];
    workers[0].answer({ id, type: 'progress', fraction: 0.25 });
    workers[0].answer({ id, type: 'progress', fraction: 0.75 });
    await Promise.resolve();
    expect(settled).toBe(false);
    workers[0].answer({ id, type: 'done', value: 10 });
    await expect(call).resolves.toEqual({ id, type: 'done', value: 10 });
    expect(heard).toEqual([0.25, 0.75]);
  });

  test('an error reply rejects with its message', async () => {
    const { calls: c, workers } = calls();
    const call = c.call({ value: 1 });
    workers[0].answer({ id: workers[0].received[0].id, type: 'error', message: 'x.obj: line 2: bad' });
    await expect(call).rejects.toThrow('x.obj: line 2: bad');
  });

  test('a failed worker rejects what waits on it, and the next request starts a new one', async () => {
    const { calls: c, workers } = calls();
    const waiting = c.call({ value: 1 });
    workers[0].fail('');
    await expect(waiting).rejects.toThrow('The test worker failed: it could not be loaded, or it stopped');
    expect(workers[0].terminated).toBe(true);
    const next = c.call({ value: 2 });
    expect(workers).toHaveLength(2);
    workers[1].answer({ id: workers[1].received[0].id, type: 'done', value: 2 });
    await expect(next).resolves.toMatchObject({ value: 2 });
  });
});
