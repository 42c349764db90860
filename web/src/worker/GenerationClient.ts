// The page's side of the generation worker: starts it, numbers the requests, and passes on only
// what answers the newest one. The worker already skips superseded work; this also drops a reply
// that was on its way when a newer request left. Recompose requests (a curliness slider dragged
// through many values) coalesce: while one is unanswered the next waits, and a later one replaces
// it, so a drag sends a few requests, not one per input event, and the last value always goes.
import type { Recipe } from '../hair/recipe';
import type { Hairstyle } from '../io/hairstyle';
import type { CurlsReply, DownloadProgress, Edit, Edited, EngineChoice, Ready, Result, WorkerReply, WorkerRequest } from './messages';

export interface GenerationEvents {
  download(progress: DownloadProgress): void;
  ready(ready: Ready): void;
  stage(stage: string, fraction: number): void;
  /** The newest request's guides (G * N_POINTS * 3), ahead of its hairstyle. */
  guides(guides: Float32Array): void;
  /** The newest request's strands from `start` on, ahead of its hairstyle. */
  strands(start: number, strands: Float32Array): void;
  result(result: Result): void;
  /** The curls of a hairstyle a result brought (the page matches them to what is on screen). */
  curls(curls: CurlsReply): void;
  /** An edit's hairstyle. */
  edited(edited: Edited): void;
  /** A failed request (id) or a failure of the worker or its models (null). */
  error(message: string, id: number | null): void;
}

/** Requests sent to the worker since the page started, by kind (for the page status). */
export interface SentCounts {
  generate: number;
  recompose: number;
  edit: number;
}

export class GenerationClient {
  private readonly worker: Worker;
  private latest = 0;
  /** Whether the newest request sent is still unanswered. */
  private inFlight = false;
  /** The recompose to send once the newest request is answered. */
  private waiting: { recipe: Recipe; copy: boolean } | null = null;
  private readonly counts: SentCounts = { generate: 0, recompose: 0, edit: 0 };

  /** @param models absolute URL of the model package folder, ending in '/'. */
  constructor(models: URL, engine: EngineChoice, private readonly events: GenerationEvents) {
    this.worker = new Worker(new URL('./worker.ts', import.meta.url), { type: 'module', name: 'tress-generation' });
    this.worker.addEventListener('message', (event: MessageEvent<WorkerReply>) => this.receive(event.data));
    this.worker.addEventListener('error', (event) => {
      events.error(`The generation worker failed: ${event.message || 'it could not be loaded'}`, null);
    });
    this.post({ type: 'init', models: models.href, engine });
  }

  /** Generates the recipe at once (the worker drops what it was doing for it). */
  generate(recipe: Recipe, copy: boolean): void {
    this.waiting = null;
    this.request({ type: 'generate', id: this.latest + 1, recipe, copy });
  }

  /** Runs the edit on the hairstyle at once (the worker drops what it was doing for it). */
  edit(edit: Edit, hairstyle: Hairstyle): void {
    this.waiting = null;
    this.request({ type: 'edit', id: this.latest + 1, edit, hairstyle });
  }

  /**
   * The current hairstyle at the recipe's curliness (a full generation if it is another
   * hairstyle): sent now if nothing is unanswered, else once the newest request is answered,
   * unless another recompose replaces it first.
   */
  recompose(recipe: Recipe, copy: boolean): void {
    if (this.inFlight) this.waiting = { recipe, copy };
    else this.request({ type: 'recompose', id: this.latest + 1, recipe, copy });
  }

  /** Whether an answer is still to come: a request unanswered or a recompose waiting. */
  get busy(): boolean {
    return this.inFlight || this.waiting !== null;
  }

  get sent(): Readonly<SentCounts> {
    return this.counts;
  }

  /** Drops the replies to every request sent so far, and the waiting one (the page shows something else now). */
  cancel(): void {
    this.latest += 1;
    this.inFlight = false;
    this.waiting = null;
  }

  dispose(): void {
    this.worker.terminate();
  }

  private request(message: Exclude<WorkerRequest, { type: 'init' }>): void {
    this.latest = message.id;
    this.inFlight = true;
    this.counts[message.type] += 1;
    this.post(message);
  }

  /** The newest request was answered: the waiting recompose, if any, goes now. */
  private answered(): void {
    this.inFlight = false;
    const next = this.waiting;
    this.waiting = null;
    if (next !== null) this.request({ type: 'recompose', id: this.latest + 1, ...next });
  }

  private post(message: WorkerRequest): void {
    this.worker.postMessage(message);
  }

  private receive(reply: WorkerReply): void {
    switch (reply.type) {
      case 'download':
        this.events.download(reply);
        break;
      case 'ready':
        this.events.ready(reply);
        break;
      case 'stage':
        if (reply.id === this.latest) this.events.stage(reply.stage, reply.fraction);
        break;
      case 'guides':
        if (reply.id === this.latest) this.events.guides(reply.guides);
        break;
      case 'strands':
        if (reply.id === this.latest) this.events.strands(reply.start, reply.strands);
        break;
      case 'result':
        if (reply.id !== this.latest) break;
        this.answered();
        this.events.result(reply);
        break;
      case 'curls':
        this.events.curls(reply);
        break;
      case 'edited':
        if (reply.id !== this.latest) break;
        this.answered();
        this.events.edited(reply);
        break;
      case 'error':
        if (reply.id === this.latest) this.answered();
        if (reply.id === null || reply.id === this.latest) this.events.error(reply.message, reply.id);
        break;
    }
  }
}
