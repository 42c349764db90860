// The file worker: reads opened files and writes saved ones with the io/ readers and writers, off
// the page's thread, which a 10,000-strand .usda or a large .obj would hold for seconds.
import { FormatError } from '../io/errors';
import { readHairstyle, writeHairstyle } from '../io/formats';
import { withGuides } from '../io/hairstyle';
import type { FileReply, FileRequest } from './fileMessages';

self.addEventListener('message', (event: MessageEvent<FileRequest>) => {
  const request = event.data;
  const { id, name } = request;
  try {
    if (request.type === 'read') {
      const hairstyle = readHairstyle(name, request.bytes);
      const transfer = [hairstyle.points, hairstyle.offsets, hairstyle.rootUv, hairstyle.guide, hairstyle.width]
        .flatMap((array) => (array === undefined ? [] : [array.buffer]));
      reply({ id, type: 'read', hairstyle }, unique(transfer));
    } else {
      const { hairstyle, guides } = request;
      const saved = guides === null ? hairstyle : withGuides(hairstyle, guides.points, guides.uv, guides.pointsPerGuide);
      // A generated groom's closest guides are the model's (its blend weights), not the rule.
      const progress = (fraction: number): void => reply({ id, type: 'progress', fraction }, []);
      const bytes = writeHairstyle(name, saved, { closest: guides?.closest, progress });
      reply({ id, type: 'written', bytes }, [bytes.buffer]);
    }
  } catch (error) {
    const message = error instanceof Error ? error.message : String(error);
    // A FormatError names the file itself; saving names it in the page's line.
    const named = request.type === 'write' || error instanceof FormatError ? message : `${name}: ${message}`;
    reply({ id, type: 'error', message: named }, []);
  }
});

function reply(message: FileReply, transfer: ArrayBufferLike[]): void {
  self.postMessage(message, { transfer: transfer as Transferable[] });
}

/** Typed arrays of one file may share a buffer: each is transferred once. */
function unique(buffers: ArrayBufferLike[]): ArrayBufferLike[] {
  return [...new Set(buffers)];
}
