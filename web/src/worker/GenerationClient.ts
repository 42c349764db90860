// The page's side of the generation worker: starts it, numbers the requests, and passes on only
// what answers the newest one. The worker already skips superseded work; this also drops a reply
// that was on its way when a newer request left.
import type { Recipe } from '../hair/recipe';
import type { DownloadProgress, EngineChoice, Ready, Result, WorkerReply, WorkerRequest } from './messages';

export interface GenerationEvents {
  download(progress: DownloadProgress): void;
  ready(ready: Ready): void;
  stage(stage: string, fraction: number): void;
  result(result: Result): void;
  /** A failed request (id) or a failure of the worker or its models (null). */
  error(message: string, id: number | null): void;
}

export class GenerationClient {
  private readonly worker: Worker;
  private latest = 0;

  /** @param models absolute URL of the model package folder, ending in '/'. */
  constructor(models: URL, engine: EngineChoice, private readonly events: GenerationEvents) {
    this.worker = new Worker(new URL('./worker.ts', import.meta.url), { type: 'module', name: 'tress-generation' });
    this.worker.addEventListener('message', (event: MessageEvent<WorkerReply>) => this.receive(event.data));
    this.worker.addEventListener('error', (event) => {
      events.error(`The generation worker failed: ${event.message || 'it could not be loaded'}`, null);
    });
    this.post({ type: 'init', models: models.href, engine });
  }

  /** Generates the recipe; returns the request id. */
  generate(recipe: Recipe, copy: boolean): number {
    return this.request({ type: 'generate', id: this.latest + 1, recipe, copy });
  }

  /** The current hairstyle at the recipe's curliness (a full generation if it is another hairstyle). */
  recompose(recipe: Recipe, copy: boolean): number {
    return this.request({ type: 'recompose', id: this.latest + 1, recipe, copy });
  }

  /** Drops the replies to every request sent so far (the page shows something else now). */
  cancel(): void {
    this.latest += 1;
  }

  dispose(): void {
    this.worker.terminate();
  }

  private request(message: Exclude<WorkerRequest, { type: 'init' }>): number {
    this.latest = message.id;
    this.post(message);
    return message.id;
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
      case 'result':
        if (reply.id === this.latest) this.events.result(reply);
        break;
      case 'error':
        if (reply.id === null || reply.id === this.latest) this.events.error(reply.message, reply.id);
        break;
    }
  }
}
