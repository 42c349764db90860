// The three.js view: one scene of named parts (head, hair, guides, ...) seen through one camera in
// one viewport or two side by side. Each viewport is a camera layer, so a part shows in the views
// that list it without being copied. Frames are drawn on demand, not in a loop: a still hairstyle
// of a million points costs nothing while nobody moves it.
//
// The drawing adapts to the renderer. Each frame's GPU time is measured (FrameClock) and the next
// frame waits until the GPU is done with the one before, so the page never queues frames behind
// a slow one (a software renderer delays input until its frames are out). Frames are sized to
// LIGHT_FRAME_MS: where the whole hairstyle takes longer (software GL: 10,000 strands in
// seconds), a frame while the camera moves or a slider is dragged draws a share of the strands
// spread over the scalp, and at rest the whole hairstyle is drawn over several frames, each adding
// strands to the last (the canvas keeps its pixels: preserveDrawingBuffer). Damping eases the
// camera out only while frames are quick: on a slow renderer each damped frame would ask for the
// next for a minute, so there a drag ends where the pointer stops.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { HEAD_CENTRE } from './canonicalHead';
import { FrameClock } from './FrameClock';

/** Something the viewer draws and, once replaced or removed, frees. */
export interface Drawable extends THREE.Object3D {
  dispose(): void;
}

/** A part that can draw a spread-out share of itself (HairMesh: a subset of its strands). */
export interface Thinnable extends Drawable {
  /** Line segments when drawn whole: what a frame's cost grows with. */
  readonly segments: number;
  /** Draws the share `from`..`to` (0 <= from < to <= 1) of itself from the next frame on. */
  span(from: number, to: number): void;
}

/** A part drawn in a cheaper form while the view moves, and always on a software renderer
 * (GuideLines: plain lines for wide ones, which there take most of a second a frame). */
export interface Movable extends Drawable {
  setMoving(moving: boolean): void;
}

/** One viewport: the parts it shows and an optional caption. */
export interface View {
  parts: readonly string[];
  label?: string;
}

const BACKGROUND = 0x1c1f26;
const FOV = 30;
// Orbit about a point a little under the head centre: hair hangs below the head more than it rises.
const TARGET = new THREE.Vector3(HEAD_CENTRE.x, HEAD_CENTRE.y - 0.04, HEAD_CENTRE.z);
// Three-quarter view from the front left, 1.15 m away: at FOV it sees y 1.37..1.99, the head with
// voluminous or shoulder-length hair.
const CAMERA_OFFSET = new THREE.Vector3(0.52, 0.15, 1.02);
/** A frame slower than this (ms of GPU time, or of waiting for the one before) turns damping off. */
export const DAMPING_MAX_FRAME_MS = 50;
/** ... and damping comes back only after this many quick frames in a row. */
const QUICK_FRAMES_TO_DAMP = 10;
/**
 * What a frame may take while the view moves (ms of GPU time): about 15 frames a second, and a
 * curliness move on screen within a tenth of a second of the slider's input (App.previewCurliness).
 */
export const LIGHT_FRAME_MS = 60;
/**
 * ... and one filling in a picture at rest: longer, as nobody is moving it (input waits for it,
 * but each frame has a cost of its own, compositing the canvas, which fewer frames pay less often).
 */
export const FILL_FRAME_MS = 250;
/** The least share of the strands a frame draws, however slow the renderer. */
export const MIN_SHARE = 0.01;
/** The view rests (and is drawn whole) this long after the last movement (ms). */
export const REST_MS = 250;
/** Renderers that draw on the CPU. */
const SOFTWARE_GL = /SwiftShader|llvmpipe|softpipe|software/i;
/** Framing leaves this much room around the hair's bounding sphere. */
const FRAME_MARGIN = 1.1;

/** Where a camera button or key puts the camera: the start view, from a side, or onto the hair. */
export type CameraView = 'reset' | 'front' | 'side' | 'back' | 'frame';

/** The last frame, for the page status (ui/pageState.ts). */
export interface FrameState {
  /** The share of the strands on screen: 1 once drawn whole, less while the view moves or fills in. */
  share: number;
  /** The share of the strands a frame draws while the view moves (1 on a quick renderer). */
  step: number;
  /** Frames drawn with part of the strands while the view moved, since the page started. */
  lightFrames: number;
  /** Frames that added strands to a picture at rest (filling it in), since the page started. */
  fillFrames: number;
}

/** The camera for the page status (ui/pageState.ts): metres, world frame. */
export interface CameraState {
  position: [number, number, number];
  target: [number, number, number];
  /** Whether the last frame was quick enough for damping. */
  damping: boolean;
}

// The head faces +z with +y up; the side view looks at its left side (+x), as the start view does.
const DIRECTIONS: Record<'front' | 'side' | 'back', THREE.Vector3> = {
  front: new THREE.Vector3(0, 0, 1),
  side: new THREE.Vector3(1, 0, 0),
  back: new THREE.Vector3(0, 0, -1),
};

export class Viewer {
  private readonly renderer: THREE.WebGLRenderer;
  /** A software renderer (SwiftShader, llvmpipe) draws parts in their cheap form always (Movable). */
  readonly software: boolean;
  private readonly camera = new THREE.PerspectiveCamera(FOV, 1, 0.01, 20);
  private readonly controls: OrbitControls;
  private readonly scene = new THREE.Scene();
  private readonly background = new THREE.Color(BACKGROUND);
  private readonly parts = new Map<string, Drawable>();
  private readonly labels = document.createElement('div');
  private readonly resizeObserver: ResizeObserver;
  private views: readonly View[] = [{ parts: [] }];
  private frame = 0;
  /** Whether a frame was asked for while the GPU was still busy with the one before. */
  private deferred = false;
  /** When the pending frame was asked for (performance.now()). */
  private requestedAt = 0;
  /** Quick frames in a row since the last slow one. */
  private quickFrames = QUICK_FRAMES_TO_DAMP;
  private waiting: (() => void)[] = [];
  /** whole()'s promises: resolved once the next frame that completes the picture is done on the GPU. */
  private completing: (() => void)[] = [];
  /** ... and those asked for once it was complete, before the GPU was done: by the next frame done. */
  private finishing: (() => void)[] = [];
  /** shown()'s promises: resolved once the next frame's commands are done on the GPU. */
  private showing: ((at: number) => void)[] = [];
  private readonly clock: FrameClock;
  /** GPU milliseconds a line segment costs, from the frames timed so far (0: none yet). */
  private msPerSegment = 0;
  /** GPU milliseconds a new picture costs besides its strands (clearing, the head, the guides). */
  private pictureMs = 0;
  /** The share of the strands on the canvas since it was last cleared. */
  private filled = 0;
  /** Whether the next frame starts a new picture (something changed) rather than fills one in. */
  private fresh = true;
  /** Whether the next new picture is a light frame (quickly()). */
  private quick = false;
  private frameState: FrameState = { share: 0, step: 1, lightFrames: 0, fillFrames: 0 };
  /** Whether what is set is a preview (setPreview): its picture is not filled in. */
  private previewing = false;
  /** Whether a pointer holds the camera (between OrbitControls' start and end). */
  private held = false;
  /** When the camera or the scene last moved (performance.now()). */
  private lastMotion = -Infinity;
  private restTimer: ReturnType<typeof setTimeout> | undefined;
  private readonly onChange = (): void => {
    this.requestRender();
    this.onCamera?.(this.cameraState());
  };
  private readonly onStart = (): void => {
    this.held = true;
    this.busy();
  };
  private readonly onEnd = (): void => {
    this.held = false;
    this.busy();
  };
  private readonly onDoubleClick = (): void => this.setCamera('frame');

  /**
   * @param onCamera called whenever the camera moves (or damping turns on or off), with where it is now.
   * @param onFrame called after each frame, with what it drew.
   */
  constructor(private readonly container: HTMLElement, private readonly onCamera?: (camera: CameraState) => void,
    private readonly onFrame?: (frame: FrameState) => void) {
    this.renderer = createRenderer();
    this.software = SOFTWARE_GL.test(rendererName(this.renderer.getContext()));
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    container.append(this.renderer.domElement);
    this.labels.className = 'view-labels';
    container.append(this.labels);

    this.scene.background = this.background;
    const lights = [
      new THREE.AmbientLight(0xffffff, 0.35),
      directional(0xfff1e0, 2.4, 0.5, 0.9, 0.7), // key, above front left
      directional(0xd8e4ff, 0.7, -0.9, 0.2, 0.3), // fill from the right
      directional(0xffffff, 0.9, 0.0, 0.6, -1.0), // rim from behind
    ];
    for (const light of lights) {
      light.layers.enableAll();
      this.scene.add(light);
    }

    this.camera.position.copy(TARGET).add(CAMERA_OFFSET);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.copy(TARGET);
    this.controls.enableDamping = true;
    this.controls.minDistance = 0.15;
    this.controls.maxDistance = 4;
    this.controls.update();
    this.controls.addEventListener('change', this.onChange);
    this.controls.addEventListener('start', this.onStart);
    this.controls.addEventListener('end', this.onEnd);
    this.renderer.domElement.addEventListener('dblclick', this.onDoubleClick);
    this.clock = new FrameClock(this.renderer.getContext() as WebGL2RenderingContext);
    this.onCamera?.(this.cameraState());

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.resize();
    // The benchmark's frame time (ui/pageState.ts): frames are drawn on demand, so it asks.
    window.__tressFrameTime = (frames) => this.frameTime(frames);
  }

  /** Puts `part` under `name`, freeing the part it replaces; null removes it. */
  set(name: string, part: Drawable | null): void {
    const old = this.parts.get(name);
    if (old === part) return;
    if (old !== undefined) {
      this.scene.remove(old);
      old.dispose();
      this.parts.delete(name);
    }
    if (part !== null) {
      this.parts.set(name, part);
      this.scene.add(part);
    }
    this.applyLayers();
    this.requestRender();
  }

  get(name: string): Drawable | undefined {
    return this.parts.get(name);
  }

  /** One viewport, or two side by side sharing the camera. */
  setViews(views: readonly View[]): void {
    if (views.length < 1 || views.length > 2) throw new Error(`The viewer shows one or two views, not ${views.length}`);
    this.views = views;
    this.labels.replaceChildren(...views.map((view, i) => {
      const label = document.createElement('div');
      label.textContent = view.label ?? '';
      label.style.left = `${(100 * i) / views.length}%`;
      label.style.width = `${100 / views.length}%`;
      return label;
    }));
    this.applyLayers();
    this.requestRender();
  }

  /**
   * Something on screen is changing now (a slider being dragged, a hairstyle that will soon be
   * replaced): frames are light until REST_MS pass without another call or camera movement.
   */
  busy(): void {
    this.lastMotion = performance.now();
    this.requestRender();
  }

  /**
   * Whether what is set is a preview of something on its way (a hairstyle's guides and first
   * strands while the rest are made): its pictures are one frame each, not filled in, since on a
   * slow renderer the frames that fill them in take the CPU the rest is being made with. Off
   * draws the picture whole.
   */
  setPreview(on: boolean): void {
    if (this.previewing === on) return;
    this.previewing = on;
    if (!on) this.requestRender();
  }

  /**
   * The next new picture is a light frame (the share of the strands LIGHT_FRAME_MS draws), then
   * filled in at rest as ever: a new hairstyle is on screen sooner than the whole of it could be.
   */
  quickly(): void {
    this.quick = true;
    this.requestRender();
  }

  /** Something on screen changed: a new picture is drawn. */
  requestRender(): void {
    this.fresh = true;
    this.schedule();
  }

  /**
   * Moves the camera: 'reset' to the start view; 'front', 'side' or 'back' to look at the target
   * from that side at the present distance; 'frame' to fit the hair (the head without hair) in
   * the view from the present direction. Any glide of a drag stops.
   */
  setCamera(view: CameraView): void {
    // An update without damping spends what is left of a damped drag's glide (and zeroes it), so
    // the glide cannot carry the camera off the view set below.
    const damping = this.controls.enableDamping;
    this.controls.enableDamping = false;
    this.controls.update();
    const target = this.controls.target;
    if (view === 'reset') {
      target.copy(TARGET);
      this.camera.position.copy(TARGET).add(CAMERA_OFFSET);
    } else if (view === 'frame') {
      const part = this.parts.get('hair') ?? this.parts.get('head');
      if (part === undefined) return;
      const box = new THREE.Box3().setFromObject(part);
      if (box.isEmpty()) return;
      const sphere = box.getBoundingSphere(new THREE.Sphere());
      // The narrower of the view's two angles decides; side by side, one view's aspect.
      const height = Math.max(this.container.clientHeight, 1);
      const aspect = this.container.clientWidth / this.views.length / height;
      const vertical = THREE.MathUtils.degToRad(FOV) / 2;
      const half = Math.min(vertical, Math.atan(Math.tan(vertical) * aspect));
      const distance = THREE.MathUtils.clamp((FRAME_MARGIN * sphere.radius) / Math.sin(half),
        this.controls.minDistance, this.controls.maxDistance);
      const direction = this.camera.position.clone().sub(target).normalize();
      target.copy(sphere.center);
      this.camera.position.copy(sphere.center).addScaledVector(direction, distance);
    } else {
      const distance = this.camera.position.distanceTo(target);
      this.camera.position.copy(target).addScaledVector(DIRECTIONS[view], distance);
    }
    this.controls.update();
    this.controls.enableDamping = damping;
    this.onChange();
  }

  cameraState(): CameraState {
    const { x, y, z } = this.camera.position;
    const t = this.controls.target;
    return { position: [x, y, z], target: [t.x, t.y, t.z], damping: this.controls.enableDamping };
  }

  /** Resolves once a frame showing what is set now has been drawn. */
  drawn(): Promise<void> {
    return new Promise((resolve) => {
      this.waiting.push(resolve);
      this.requestRender();
    });
  }

  /**
   * Resolves once the picture on the canvas is whole (every strand of what is set drawn) and done
   * on the GPU: at once if it is, else with the frame that completes it (after the view rests, if
   * it moves).
   */
  whole(): Promise<void> {
    const drawn = !this.fresh && this.filled >= 1 && this.frame === 0 && !this.deferred;
    if (drawn && !this.clock.busy) return Promise.resolve();
    // Drawn, but the GPU is still at it: answered when the frame it is drawing is done.
    return new Promise((resolve) => (drawn ? this.finishing : this.completing).push(resolve));
  }

  /**
   * Resolves with performance.now() once a frame showing what is set now (whole, or a share of
   * the strands while the view moves or fills in) is done on the GPU: when it is on screen.
   */
  shown(): Promise<number> {
    return new Promise((resolve) => {
      this.showing.push(resolve);
      this.requestRender();
    });
  }

  /**
   * Mean milliseconds per frame over `frames` frames of what is set now, drawn back to back, each
   * finished before the next (a one-pixel read back waits for the GPU). One frame first, not
   * counted, so uploads and shader compiles are not frame time.
   */
  frameTime(frames: number): number {
    const gl = this.renderer.getContext();
    const pixel = new Uint8Array(4);
    const frame = () => {
      this.draw(0, 1, false);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    };
    frame();
    const start = performance.now();
    for (let i = 0; i < frames; i++) frame();
    return (performance.now() - start) / Math.max(frames, 1);
  }

  dispose(): void {
    if (window.__tressFrameTime !== undefined) delete window.__tressFrameTime;
    cancelAnimationFrame(this.frame);
    clearTimeout(this.restTimer);
    this.clock.dispose();
    this.resizeObserver.disconnect();
    this.renderer.domElement.removeEventListener('dblclick', this.onDoubleClick);
    this.controls.removeEventListener('change', this.onChange);
    this.controls.removeEventListener('start', this.onStart);
    this.controls.removeEventListener('end', this.onEnd);
    this.controls.dispose();
    for (const name of [...this.parts.keys()]) this.set(name, null);
    this.renderer.dispose();
    this.renderer.domElement.remove();
    this.labels.remove();
  }

  private applyLayers(): void {
    for (const [name, part] of this.parts) {
      let mask = 0;
      this.views.forEach((view, i) => {
        if (view.parts.includes(name)) mask |= 1 << i;
      });
      part.traverse((object) => {
        object.layers.mask = mask;
      });
    }
  }

  private resize(): void {
    this.renderer.setSize(this.container.clientWidth, this.container.clientHeight, false);
    this.requestRender();
  }

  /** A frame at the next animation frame, once the GPU is done with the last one. */
  private schedule(): void {
    if (this.frame !== 0 || this.deferred) return;
    this.requestedAt = performance.now();
    if (this.clock.busy) this.deferred = true;
    else this.frame = requestAnimationFrame(() => this.animationFrame());
  }

  /** The GPU is done with the last frame: the frame asked for meanwhile, if any, comes now. */
  private resume(): void {
    if (!this.deferred) return;
    this.deferred = false;
    this.frame = requestAnimationFrame(() => this.animationFrame());
  }

  /**
   * A frame: a new picture (the first `step` of the strands with everything else) or, at rest,
   * the next `step` of the strands added to the picture on the canvas. Its GPU time, once known,
   * sizes the step and decides whether the camera damps: after a slow frame it does not, so a
   * drag or zoom moves the camera to its end at once and asks for no more frames.
   */
  private animationFrame(): void {
    this.frame = 0;
    const start = performance.now();
    const wait = start - this.requestedAt;
    const moving = this.moving(start);
    const fresh = this.fresh;
    const from = fresh ? 0 : this.filled;
    const segments = this.segments();
    // quickly() asks for a new picture too, so a quick frame is always a fresh one.
    const to = Math.min(from + this.stepFor(segments, fresh, moving || this.quick), 1);
    this.fresh = false;
    this.quick = false;
    this.draw(from, to, moving);
    this.filled = to;
    const showing = this.showing;
    this.showing = [];
    // The frame that completes the picture completes whole()'s promises once it is on screen,
    // so a page that says ready has nothing left for the GPU to draw.
    const completing = to >= 1 ? this.completing : [];
    if (to >= 1) this.completing = [];
    const shown = (): void => {
      const at = performance.now();
      for (const resolve of showing) resolve(at);
      for (const resolve of completing) resolve();
      const finishing = this.finishing;
      this.finishing = [];
      for (const resolve of finishing) resolve();
    };
    const timed = this.clock.time((ms) => {
      if (ms !== null) this.timed(ms, wait, fresh, (to - from) * segments);
      shown();
      this.resume();
    });
    // Untimed (no fence, or one still pending): the frame is taken as shown once issued.
    if (!timed) shown();
    // A frame the clock could not time still counts for damping by how long it waited.
    if (!timed && wait > DAMPING_MAX_FRAME_MS) this.damp(wait);
    const { lightFrames, fillFrames } = this.frameState;
    this.frameState = { share: to, step: this.stepFor(segments, false, true), lightFrames: lightFrames + (moving && to < 1 ? 1 : 0),
      fillFrames: fillFrames + (from > 0 ? 1 : 0) };
    if (to < 1 && moving) this.restAfter(start);
    else if (to < 1 && !this.previewing) this.schedule();
    if (to >= 1 || moving) this.release();
    this.onFrame?.(this.frameState);
  }

  /**
   * The share of `segments` a frame draws within LIGHT_FRAME_MS (FILL_FRAME_MS at rest): all of
   * them until a frame has been timed, or where they fit; a new picture (`fresh`) has the rest of
   * it to draw besides.
   */
  private stepFor(segments: number, fresh: boolean, moving: boolean): number {
    if (this.msPerSegment === 0 || segments === 0) return 1;
    const fits = ((moving ? LIGHT_FRAME_MS : FILL_FRAME_MS) - (fresh ? this.pictureMs : 0)) / this.msPerSegment;
    return Math.min(Math.max(fits / segments, MIN_SHARE), 1);
  }

  /**
   * A frame of `segments` took `ms` of GPU time after waiting `wait` for its turn: a frame that
   * only added strands says what a segment costs, a new picture what the rest of it costs.
   */
  private timed(ms: number, wait: number, fresh: boolean, segments: number): void {
    if (segments > 0 && (!fresh || this.msPerSegment === 0)) {
      const perSegment = ms / segments;
      // Half the last and half the new, against one frame slowed by something else on the machine.
      this.msPerSegment = this.msPerSegment === 0 ? perSegment : (this.msPerSegment + perSegment) / 2;
    } else if (fresh) {
      this.pictureMs = Math.max(ms - this.msPerSegment * segments, 0);
    }
    this.frameState = { ...this.frameState, step: this.stepFor(this.segments(), false, true) };
    this.onFrame?.(this.frameState);
    this.damp(Math.max(ms, wait));
  }

  /** Damping on after QUICK_FRAMES_TO_DAMP quick frames in a row, off after a slow one. */
  private damp(ms: number): void {
    this.quickFrames = ms <= DAMPING_MAX_FRAME_MS ? this.quickFrames + 1 : 0;
    const damping = this.quickFrames >= QUICK_FRAMES_TO_DAMP;
    if (damping !== this.controls.enableDamping) {
      this.controls.enableDamping = damping;
      // Without damping, the next update moves the camera by what is left of the glide, at once.
      if (!damping) this.controls.update();
      this.onCamera?.(this.cameraState());
    }
  }

  private moving(now: number): boolean {
    return this.held || now - this.lastMotion < REST_MS;
  }

  /** Line segments of the thinnable parts shown in some view. */
  private segments(): number {
    let sum = 0;
    for (const part of this.parts.values()) if (isThinnable(part) && part.layers.mask !== 0) sum += part.segments;
    return sum;
  }

  /** Draws a new picture once the view has rested for REST_MS (after a light frame). */
  private restAfter(now: number): void {
    clearTimeout(this.restTimer);
    const check = (): void => {
      const at = performance.now();
      if (this.moving(at)) this.restTimer = setTimeout(check, Math.max(this.lastMotion + REST_MS - at, 20));
      else this.requestRender();
    };
    this.restTimer = setTimeout(check, Math.max(this.lastMotion + REST_MS - now, 20));
  }

  /** Resolves drawn()'s promises: what is set now is on screen (whole, or light while moving). */
  private release(): void {
    const waiting = this.waiting;
    this.waiting = [];
    for (const resolve of waiting) resolve();
  }

  /**
   * Draws the strands' share `from`..`to`; from 0 a new picture (cleared, with every part, those
   * that can in their cheaper form while `moving`), else the strands alone onto the picture there.
   */
  private draw(from: number, to: number, moving: boolean): void {
    const fresh = from === 0;
    for (const part of this.parts.values()) {
      if (isThinnable(part)) part.span(from, to);
      else part.visible = fresh;
      if (isMovable(part)) part.setMoving(moving || this.software);
    }
    // A colour background clears whatever autoClear says.
    this.scene.background = fresh ? this.background : null;
    this.renderer.autoClear = fresh;
    // With damping this moves the camera on and asks for the next frame until it settles.
    this.controls.update();
    const width = this.container.clientWidth;
    const height = Math.max(this.container.clientHeight, 1);
    const n = this.views.length;
    this.renderer.setScissorTest(n > 1);
    for (let i = 0; i < n; i++) {
      const left = Math.round((i * width) / n);
      const w = Math.max(Math.round(((i + 1) * width) / n) - left, 1);
      this.renderer.setViewport(left, 0, w, height);
      this.renderer.setScissor(left, 0, w, height);
      this.camera.aspect = w / height;
      this.camera.updateProjectionMatrix();
      this.camera.layers.set(i);
      this.renderer.render(this.scene, this.camera);
    }
    for (const part of this.parts.values()) part.visible = true;
  }
}

/**
 * A renderer whose canvas keeps its pixels between frames, so a slow renderer fills a picture in
 * over several; multisampled except on a software renderer, where multisampling costs several
 * times a frame's time for little to see (web/README.md).
 */
function createRenderer(): THREE.WebGLRenderer {
  // The plain one first: a context takes most of a second to make on a software renderer, and
  // a fraction of that on a GPU, which pays for the second.
  const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
  if (SOFTWARE_GL.test(rendererName(renderer.getContext()))) return renderer;
  renderer.dispose();
  return new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
}

/** The GPU's name as the browser gives it (WEBGL_debug_renderer_info where it has it). */
function rendererName(gl: WebGLRenderingContext | WebGL2RenderingContext): string {
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  return String(gl.getParameter(info === null ? gl.RENDERER : info.UNMASKED_RENDERER_WEBGL) ?? '');
}

function isThinnable(part: Drawable): part is Thinnable {
  return typeof (part as Partial<Thinnable>).span === 'function';
}

function isMovable(part: Drawable): part is Movable {
  return typeof (part as Partial<Movable>).setMoving === 'function';
}

function directional(colour: number, intensity: number, x: number, y: number, z: number): THREE.DirectionalLight {
  // A directional light shines from its position toward its target, which stays at the origin.
  const light = new THREE.DirectionalLight(colour, intensity);
  light.position.set(x, y, z);
  return light;
}
