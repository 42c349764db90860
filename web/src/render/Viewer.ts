// The three.js view: one scene of named parts (head, hair, guides, ...) seen through one camera in
// one viewport or two side by side. Each viewport is a camera layer, so a part shows in the views
// that list it without being copied. Frames are drawn on demand, not in a loop: a still hairstyle
// of a million points costs nothing while nobody moves it.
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
  private waiting: (() => void)[] = [];

  constructor(private readonly container: HTMLElement) {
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
    this.controls.addEventListener('change', () => this.requestRender());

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
    if (this.frame === 0) this.frame = requestAnimationFrame(() => this.draw());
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
