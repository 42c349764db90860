// How long the GPU takes over a frame, without waiting for it on the page's thread: a WebGL2
// fence after the frame's commands, polled from timers. A software renderer (SwiftShader) may
// return from the draw calls at once and spend seconds on them after, so the time of the calls
// says nothing; reading a pixel back would say it but freeze the page for as long.
const POLL_MS = 4;

export class FrameClock {
  private pending: WebGLSync | null = null;
  private timer: ReturnType<typeof setTimeout> | undefined;

  constructor(private readonly gl: WebGL2RenderingContext) {}

  /** Whether a frame is being timed: one at a time, so a frame drawn meanwhile goes untimed. */
  get busy(): boolean {
    return this.pending !== null;
  }

  /**
   * Times the frame whose commands were just issued: `done` gets the milliseconds from now until
   * the GPU finished them (and whatever was queued before them), or null if the context was lost
   * meanwhile. Returns false (and never calls `done`) when another frame is still being timed or
   * the context gives no fence.
   */
  time(done: (ms: number | null) => void): boolean {
    if (this.pending !== null) return false;
    const gl = this.gl;
    const sync = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
    if (sync === null) return false;
    gl.flush();
    this.pending = sync;
    const start = performance.now();
    const poll = (): void => {
      const status = gl.getSyncParameter(sync, gl.SYNC_STATUS);
      if (status === gl.SIGNALED || status === null || gl.isContextLost()) {
        gl.deleteSync(sync);
        this.pending = null;
        done(status === gl.SIGNALED ? performance.now() - start : null);
      } else {
        this.timer = setTimeout(poll, POLL_MS);
      }
    };
    this.timer = setTimeout(poll, POLL_MS);
    return true;
  }

  dispose(): void {
    clearTimeout(this.timer);
    if (this.pending !== null && !this.gl.isContextLost()) this.gl.deleteSync(this.pending);
    this.pending = null;
  }
}
