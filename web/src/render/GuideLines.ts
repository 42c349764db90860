// The guide strands as screen-space wide lines: WebGL draws GL lines 1 pixel wide whatever the
// width asked, so the guides use three's instanced LineSegments2, which can stand out beside the
// 1-pixel dense strands.
import * as THREE from 'three';
import { LineMaterial } from 'three/examples/jsm/lines/LineMaterial.js';
import { LineSegments2 } from 'three/examples/jsm/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/examples/jsm/lines/LineSegmentsGeometry.js';

const GUIDE_COLOUR = 0x4fd1ff;
const WIDTH_PX = 2.5;

const viewport = new THREE.Vector4();

export class GuideLines extends LineSegments2 {
  declare geometry: LineSegmentsGeometry;
  declare material: LineMaterial;

  /**
   * @param points G * pointsPerStrand * 3 guide points, guide after guide, root first.
   */
  constructor(points: Float32Array, pointsPerStrand: number) {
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
    super(geometry, new LineMaterial({ color: GUIDE_COLOUR, linewidth: WIDTH_PX, worldUnits: false }));
    this.frustumCulled = false;
  }

  // The width is in pixels of the viewport being drawn, which changes with the side-by-side views.
  override onBeforeRender(renderer: THREE.WebGLRenderer): void {
    renderer.getCurrentViewport(viewport);
    const ratio = renderer.getPixelRatio();
    this.material.resolution.set(viewport.z / ratio, viewport.w / ratio);
  }

  dispose(): void {
    this.geometry.dispose();
    this.material.dispose();
  }
}
