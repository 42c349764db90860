// The guide strands as screen-space wide lines: WebGL draws GL lines 1 pixel wide whatever the
// width asked, so the guides use three's instanced LineSegments2, which can stand out beside the
// 1-pixel dense strands. While the view moves, and on a software renderer, they are drawn as
// plain 1-pixel lines instead (setMoving): there the wide lines of 512 guides take most of a second
// a frame, and input waits for the frame.
import * as THREE from 'three';
import { LineMaterial } from 'three/examples/jsm/lines/LineMaterial.js';
import { LineSegments2 } from 'three/examples/jsm/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/examples/jsm/lines/LineSegmentsGeometry.js';

const GUIDE_COLOUR = 0x4fd1ff;
const WIDTH_PX = 2.5;

const viewport = new THREE.Vector4();

export class GuideLines extends THREE.Group {
  private readonly wide: LineSegments2;
  private readonly thin: THREE.LineSegments<THREE.BufferGeometry, THREE.LineBasicMaterial>;

  /**
   * @param points G * pointsPerStrand * 3 guide points, guide after guide, root first.
   */
  constructor(points: Float32Array, pointsPerStrand: number) {
    super();
    const guides = points.length / (3 * pointsPerStrand);
    const segments = new Float32Array(guides * (pointsPerStrand - 1) * 6);
    let k = 0;
    for (let g = 0; g < guides; g++) {
      for (let i = 0; i < pointsPerStrand - 1; i++) {
        const a = 3 * (g * pointsPerStrand + i);
        segments.set(points.subarray(a, a + 6), k);
        k += 6;
      }
    }
    const geometry = new LineSegmentsGeometry();
    geometry.setPositions(segments);
    this.wide = new LineSegments2(geometry, new LineMaterial({ color: GUIDE_COLOUR, linewidth: WIDTH_PX, worldUnits: false }));
    // The width is in pixels of the viewport being drawn, which changes with the side-by-side views.
    this.wide.onBeforeRender = (renderer) => {
      renderer.getCurrentViewport(viewport);
      const ratio = renderer.getPixelRatio();
      this.wide.material.resolution.set(viewport.z / ratio, viewport.w / ratio);
    };
    const thin = new THREE.BufferGeometry();
    thin.setAttribute('position', new THREE.BufferAttribute(segments, 3));
    this.thin = new THREE.LineSegments(thin, new THREE.LineBasicMaterial({ color: GUIDE_COLOUR }));
    this.thin.visible = false;
    for (const lines of [this.wide, this.thin]) {
      lines.frustumCulled = false;
      this.add(lines);
    }
  }

  /** Plain lines while the view moves, wide ones at rest, from the next frame on. */
  setMoving(moving: boolean): void {
    this.wide.visible = !moving;
    this.thin.visible = moving;
  }

  dispose(): void {
    this.wide.geometry.dispose();
    this.wide.material.dispose();
    this.thin.geometry.dispose();
    this.thin.material.dispose();
  }
}
