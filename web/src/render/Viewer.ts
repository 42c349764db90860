// The three.js view: one scene of named parts (head, hair, guides, ...) seen through one camera in
// one viewport or two side by side. Each viewport is a camera layer, so a part shows in the views
// that list it without being copied. Frames are drawn on demand, not in a loop: a still hairstyle
// of a million points costs nothing while nobody moves it. Damping eases the camera out only while
// frames are quick: on a slow renderer (software GL, a 10,000-strand frame in seconds) each damped
// frame would ask for the next for a minute, so there a drag ends where the pointer stops.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { HEAD_CENTRE } from './canonicalHead';

/** Something the viewer draws and, once replaced or removed, frees. */
export interface Drawable extends THREE.Object3D {
  dispose(): void;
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
/** A frame slower than this (ms, drawing or waiting for the one before) turns damping off for the next. */
export const DAMPING_MAX_FRAME_MS = 50;
/**
 * ... and damping comes back only after this many quick frames in a row: on a slow renderer a frame
 * after a pause comes at once (nothing before it to wait for), so one quick frame says little.
 */
const QUICK_FRAMES_TO_DAMP = 10;
/** Framing leaves this much room around the hair's bounding sphere. */
const FRAME_MARGIN = 1.1;

/** Where a camera button or key puts the camera: the start view, from a side, or onto the hair. */
export type CameraView = 'reset' | 'front' | 'side' | 'back' | 'frame';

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
  private readonly camera = new THREE.PerspectiveCamera(FOV, 1, 0.01, 20);
  private readonly controls: OrbitControls;
  private readonly scene = new THREE.Scene();
  private readonly parts = new Map<string, Drawable>();
  private readonly labels = document.createElement('div');
  private readonly resizeObserver: ResizeObserver;
  private views: readonly View[] = [{ parts: [] }];
  private frame = 0;
  /** When the pending frame was asked for (performance.now()). */
  private requestedAt = 0;
  /** Quick frames in a row since the last slow one. */
  private quickFrames = QUICK_FRAMES_TO_DAMP;
  private waiting: (() => void)[] = [];
  private readonly onChange = (): void => {
    this.requestRender();
    this.onCamera?.(this.cameraState());
  };
  private readonly onDoubleClick = (): void => this.setCamera('frame');

  /** @param onCamera called whenever the camera moves, with where it is now. */
  constructor(private readonly container: HTMLElement, private readonly onCamera?: (camera: CameraState) => void) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    container.append(this.renderer.domElement);
    this.labels.className = 'view-labels';
    container.append(this.labels);

    this.scene.background = new THREE.Color(BACKGROUND);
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
    this.renderer.domElement.addEventListener('dblclick', this.onDoubleClick);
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

  requestRender(): void {
    if (this.frame !== 0) return;
    this.requestedAt = performance.now();
    this.frame = requestAnimationFrame(() => this.animationFrame());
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
   * Mean milliseconds per frame over `frames` frames of what is set now, drawn back to back, each
   * finished before the next (a one-pixel read back waits for the GPU). One frame first, not
   * counted, so uploads and shader compiles are not frame time.
   */
  frameTime(frames: number): number {
    const gl = this.renderer.getContext();
    const pixel = new Uint8Array(4);
    const frame = () => {
      this.draw();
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
    this.resizeObserver.disconnect();
    this.renderer.domElement.removeEventListener('dblclick', this.onDoubleClick);
    this.controls.removeEventListener('change', this.onChange);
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

  /**
   * A frame asked for by requestRender. How long it took to come (a slow renderer delays it until
   * the one before is done) or to draw decides whether the next frames damp: the one after a
   * slow frame (and the next few) does not, so a drag or zoom moves the camera to its end at once and asks for no
   * more frames.
   */
  private animationFrame(): void {
    const start = performance.now();
    const wait = start - this.requestedAt;
    this.draw();
    const took = Math.max(wait, performance.now() - start);
    this.quickFrames = took <= DAMPING_MAX_FRAME_MS ? this.quickFrames + 1 : 0;
    const damping = this.quickFrames >= QUICK_FRAMES_TO_DAMP;
    if (damping !== this.controls.enableDamping) {
      this.controls.enableDamping = damping;
      // Without damping, the next update moves the camera by what is left of the glide, at once.
      if (!damping) this.controls.update();
    }
  }

  private draw(): void {
    this.frame = 0;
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
    const waiting = this.waiting;
    this.waiting = [];
    for (const resolve of waiting) resolve();
  }
}

function directional(colour: number, intensity: number, x: number, y: number, z: number): THREE.DirectionalLight {
  // A directional light shines from its position toward its target, which stays at the origin.
  const light = new THREE.DirectionalLight(colour, intensity);
  light.position.set(x, y, z);
  return light;
}
