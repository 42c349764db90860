// The alignment worker: fits and conforms opened files (hair/align.ts) off the page's thread,
// which a groom of thousands of strands would hold for seconds.
import { alignToScalp, FIT_THRESHOLD, rootDistance } from '../hair/align';
import type { AlignReply, AlignRequest } from './alignMessages';

self.addEventListener('message', (event: MessageEvent<AlignRequest>) => {
  const { id, hairstyle } = event.data;
  let reply: AlignReply;
  try {
    reply = rootDistance(hairstyle) <= FIT_THRESHOLD ? { id, type: 'in frame' }
      : { id, type: 'fitted', alignment: alignToScalp(hairstyle) };
  } catch (error) {
    reply = { id, type: 'error', message: error instanceof Error ? error.message : String(error) };
  }
  const transfer = reply.type === 'fitted' ? [reply.alignment.hairstyle.points.buffer] : [];
  self.postMessage(reply, { transfer });
});
