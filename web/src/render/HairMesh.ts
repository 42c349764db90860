// Dense strands as one LineSegments draw, shaded as fibres (Kajiya-Kay): a line has a tangent,
// not a normal, so diffuse and highlights come from the angle between tangent and light.
import * as THREE from 'three';
import { HEAD_CENTRE } from './canonicalHead';
import { spreadOrder } from './spreadOrder';

const vertexShader = /* glsl */ `
in vec4 strandTangent; // xyz unit tangent, w the strand's colour variation in [-1, 1]
in float along;        // 0 at the root, 1 at the tip
uniform vec3 centre; // the head's: the direction away from it stands in for a normal
out vec3 vTangent;
out vec3 vRadial;
out vec3 vView;
out float vAlong;
out float vVariation;

void main() {
  vec4 mv = modelViewMatrix * vec4(position, 1.0);
  // A direction, so the linear part of modelView, not the normal matrix.
  vTangent = mat3(modelViewMatrix) * strandTangent.xyz;
  vRadial = mat3(modelViewMatrix) * (position - centre);
  vView = -mv.xyz;
  vAlong = along;
  vVariation = strandTangent.w;
  gl_Position = projectionMatrix * mv;
}
`;

const fragmentShader = /* glsl */ `
#include <common>
#include <lights_pars_begin>
uniform vec3 diffuse;
uniform float opacity;
in vec3 vTangent;
in vec3 vRadial;
in vec3 vView;
in float vAlong;
in float vVariation;

void main() {
  vec3 T = normalize(vTangent);
  vec3 V = normalize(vView);
  vec3 N = normalize(vRadial);
  // Roots sit in the shadow of the hair above them; tips catch more light.
  float rootToTip = mix(0.45, 1.1, smoothstep(0.0, 0.7, vAlong));
  vec3 base = diffuse * (1.0 + 0.22 * vVariation) * rootToTip;
  vec3 colour = base * ambientLightColor;
#if NUM_DIR_LIGHTS > 0
  for (int i = 0; i < NUM_DIR_LIGHTS; i++) {
    vec3 L = directionalLights[i].direction;
    float TL = dot(T, L);
    float kkDiffuse = sqrt(max(0.0, 1.0 - TL * TL));
    // The far side of the head is shadowed by the hair in front: a wrapped radial term.
    float side = clamp(0.35 + 0.65 * dot(N, L), 0.0, 1.0);
    float TH = dot(T, normalize(L + V));
    float sinTH = sqrt(max(0.0, 1.0 - TH * TH));
    // A sharp white highlight and a broad one in the hair's own colour (Marschner's R and TRT).
    vec3 highlight = vec3(0.22) * pow(sinTH, 160.0) + base * 0.5 * pow(sinTH, 24.0);
    colour += directionalLights[i].color * side * (base * kkDiffuse + highlight * rootToTip);
  }
#endif
  gl_FragColor = vec4(colour, opacity);
  #include <tonemapping_fragment>
  #include <colorspace_fragment>
}
`;

const OVERLAY_OPACITY = 0.3;

export class HairMesh extends THREE.LineSegments<THREE.BufferGeometry, THREE.ShaderMaterial> {
  /** Strands in the hairstyle. */
  readonly strandCount: number;
  /** Line segments when drawn whole: what a frame's cost grows with (Viewer's thinning). */
  readonly segments: number;
  /** Segments of the first i strands in the index's order (spreadOrder), i = 0..N. */
  private readonly segmentsBefore: Uint32Array;

  /**
   * @param points P * 3 strand points, strand after strand, root first (kept, not copied).
   * @param offsets N + 1: strand i is points offsets[i] .. offsets[i + 1] - 1.
   */
  constructor(points: Float32Array, private readonly offsets: Uint32Array, colour: THREE.ColorRepresentation) {
    const { geometry, segmentsBefore } = strandGeometry(points, offsets);
    super(geometry, new THREE.ShaderMaterial({
      lights: true,
      uniforms: THREE.UniformsUtils.merge([
        THREE.UniformsLib.lights,
        { diffuse: { value: new THREE.Color() }, centre: { value: HEAD_CENTRE.clone() }, opacity: { value: 1.0 } },
      ]),
      vertexShader,
      fragmentShader,
    }));
    this.strandCount = offsets.length - 1;
    this.segmentsBefore = segmentsBefore;
    this.segments = segmentsBefore[this.strandCount];
    this.setColour(colour);
    // Hair around the head is always in view; culling would cost a pass over every point.
    this.frustumCulled = false;
  }

  /**
   * Overlay (guides drawn inside the hair): the strands go faint and stop writing depth, so the
   * guides within the hair volume show through them while the head still hides what is behind it.
   */
  setOverlay(on: boolean): void {
    this.material.uniforms.opacity.value = on ? OVERLAY_OPACITY : 1.0;
    this.material.transparent = on;
    this.material.depthWrite = !on;
    this.material.needsUpdate = true;
  }

  /**
   * Draws the share `from`..`to` of the strands from the next frame on, in the index's spread
   * order: any share of them covers the whole scalp.
   */
  span(from: number, to: number): void {
    const first = this.segmentsBefore[this.strandAt(from)];
    this.geometry.setDrawRange(2 * first, 2 * (this.segmentsBefore[this.strandAt(to)] - first));
  }

  private strandAt(share: number): number {
    return Math.min(Math.max(Math.ceil(share * this.strandCount), 0), this.strandCount);
  }

  /**
   * The same strands in new places (another curliness or curl seed: N strands of the same point
   * counts): positions and tangents replaced, the index and the rest kept, so nothing but the
   * points is built or uploaded again.
   */
  setPoints(points: Float32Array): void {
    const position = this.geometry.getAttribute('position') as THREE.BufferAttribute;
    if (points.length !== position.array.length) {
      throw new Error(`setPoints needs ${position.array.length / 3} points, got ${points.length / 3}`);
    }
    const tangent = this.geometry.getAttribute('strandTangent') as THREE.BufferAttribute;
    writeTangents(points, this.offsets, tangent.array as Int8Array);
    // The attribute keeps its GL buffer and uploads the new array into it, whole (setStrands'
    // parts still to go are in it).
    position.array = points;
    for (const attribute of [position, tangent]) {
      attribute.clearUpdateRanges();
      attribute.needsUpdate = true;
    }
  }

  /**
   * Strands `first`.. in new places (`points`, N_POINTS-long strands' worth of them, as many as
   * it holds): written into the mesh's points, and only their part uploaded.
   */
  setStrands(first: number, points: Float32Array): void {
    const position = this.geometry.getAttribute('position') as THREE.BufferAttribute;
    const from = 3 * this.offsets[first];
    if (from + points.length > position.array.length) {
      throw new Error(`setStrands: ${points.length / 3} points from strand ${first} run past the mesh's ${position.array.length / 3}`);
    }
    (position.array as Float32Array).set(points, from);
    let last = first;
    while (last < this.strandCount && 3 * this.offsets[last + 1] <= from + points.length) last++;
    const tangent = this.geometry.getAttribute('strandTangent') as THREE.BufferAttribute;
    writeTangents(position.array as Float32Array, this.offsets, tangent.array as Int8Array, first, last);
    position.addUpdateRange(from, points.length);
    position.needsUpdate = true;
    tangent.addUpdateRange(4 * this.offsets[first], 4 * (this.offsets[last] - this.offsets[first]));
    tangent.needsUpdate = true;
  }

  setColour(colour: THREE.ColorRepresentation): void {
    (this.material.uniforms.diffuse.value as THREE.Color).set(colour);
  }

  dispose(): void {
    this.geometry.dispose();
    this.material.dispose();
  }
}

/** The strands' geometry, its index strand after strand in spreadOrder, and the index's segment counts. */
function strandGeometry(points: Float32Array, offsets: Uint32Array): { geometry: THREE.BufferGeometry; segmentsBefore: Uint32Array } {
  const n = offsets.length - 1;
  const count = points.length / 3;
  // Int8 tangents and a Uint8 position along the strand: 5 bytes a point beside the 12 of xyz,
  // which keeps 100,000 strands of 100 points within a browser's buffer budget.
  const tangent = new Int8Array(count * 4);
  writeTangents(points, offsets, tangent);
  const along = new Uint8Array(count);
  for (let s = 0; s < n; s++) {
    const first = offsets[s];
    const last = offsets[s + 1] - 1;
    for (let i = first; i <= last; i++) along[i] = Math.round((255 * (i - first)) / Math.max(last - first, 1));
  }
  const index = new Uint32Array((count - n) * 2);
  const segmentsBefore = new Uint32Array(n + 1);
  const order = spreadOrder(n);
  let k = 0;
  for (let j = 0; j < n; j++) {
    const s = order[j];
    for (let i = offsets[s]; i < offsets[s + 1] - 1; i++) {
      index[k++] = i;
      index[k++] = i + 1;
    }
    segmentsBefore[j + 1] = k / 2;
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(points, 3));
  geometry.setAttribute('strandTangent', new THREE.BufferAttribute(tangent, 4, true));
  geometry.setAttribute('along', new THREE.BufferAttribute(along, 1, true));
  geometry.setIndex(new THREE.BufferAttribute(index, 1));
  return { geometry, segmentsBefore };
}

/**
 * Each point's unit tangent, Int8 (central differences inside the strand, one-sided at its
 * ends), and in w its strand's colour variation; of strands from..to.
 */
function writeTangents(points: Float32Array, offsets: Uint32Array, tangent: Int8Array, from = 0, to = offsets.length - 1): void {
  for (let s = from; s < to; s++) {
    const first = offsets[s];
    const last = offsets[s + 1] - 1;
    const variation = Math.round(127 * strandVariation(s));
    for (let i = first; i <= last; i++) {
      const a = 3 * Math.max(i - 1, first);
      const b = 3 * Math.min(i + 1, last);
      const dx = points[b] - points[a];
      const dy = points[b + 1] - points[a + 1];
      const dz = points[b + 2] - points[a + 2];
      // Math.hypot guards against overflow that strand coordinates never reach, at ~3 x the cost
      // of the square root: this loop runs over every point on every curliness move.
      const scale = 127 / (Math.sqrt(dx * dx + dy * dy + dz * dz) || 1);
      tangent[4 * i] = Math.round(dx * scale);
      tangent[4 * i + 1] = Math.round(dy * scale);
      tangent[4 * i + 2] = Math.round(dz * scale);
      tangent[4 * i + 3] = variation;
    }
  }
}

/** A fixed pseudo-random value in [-1, 1] per strand index, so a hairstyle always looks the same. */
function strandVariation(strand: number): number {
  let h = Math.imul(strand ^ 0x9e3779b9, 0x85ebca6b);
  h = Math.imul(h ^ (h >>> 13), 0xc2b2ae35);
  h ^= h >>> 16;
  return (h >>> 0) / 0x7fffffff - 1;
}
