// Dense strands as one LineSegments draw, shaded as fibres (Kajiya-Kay): a line has a tangent,
// not a normal, so diffuse and highlights come from the angle between tangent and light. The
// tangent comes from the points themselves: one buffer of points is read three times, at each
// vertex and one point either side (attribute offsets), so new points (another curliness, a
// chunk of strands) are one upload with nothing computed per point first. The hairstyle's curls
// come the same way (setCurls): the shader adds a multiple of them, so another curliness is on
// screen in the next frame, before the worker's exact strands come.
import * as THREE from 'three';
import { HEAD_CENTRE } from './canonicalHead';
import { spreadOrder } from './spreadOrder';

// The shading is worked out at the vertices and interpolated along each segment: a strand's
// segments are a hundredth of it and a pixel wide, so per fragment it looked the same, and on a
// software renderer it was most of a frame's time (a 10,000-strand frame on SwiftShader 0.5-0.7 x
// as long per vertex; a screenshot differs by 0.08 / 255 a channel).
const vertexShader = /* glsl */ `
#include <common>
#include <lights_pars_begin>
in vec3 before;       // the point before this one in the buffer, and after it:
in vec3 after;        // this strand's neighbours, but at its root and its tip
in float along;       // 0 at the root, 1 at the tip
in float variation;   // the strand's colour variation in [-1, 1]
uniform vec3 centre; // the head's: the direction away from it stands in for a normal
uniform vec3 diffuse;
in vec3 curlBefore;   // the curl offsets at curliness 1, read as the points are
in vec3 curl;         // (0 where the mesh has none)
in vec3 curlAfter;
uniform float curlShift; // curliness shown - the points' curliness: 0 shows the points as they are
out vec3 vColour;

void main() {
  vec3 p = position + curlShift * curl;
  vec3 b = before + curlShift * curlBefore;
  vec3 a = after + curlShift * curlAfter;
  vec4 mv = modelViewMatrix * vec4(p, 1.0);
  // Central differences inside the strand, one-sided at its ends (along is exactly 0 and 1 there).
  vec3 d = (along < 1.0 ? a : p) - (along > 0.0 ? b : p);
  // A direction, so the linear part of modelView, not the normal matrix.
  vec3 T = normalize(mat3(modelViewMatrix) * d);
  vec3 N = normalize(mat3(modelViewMatrix) * (p - centre));
  vec3 V = normalize(-mv.xyz);
  // Roots sit in the shadow of the hair above them; tips catch more light.
  float rootToTip = mix(0.45, 1.1, smoothstep(0.0, 0.7, along));
  vec3 base = diffuse * (1.0 + 0.22 * variation) * rootToTip;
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
  vColour = colour;
  gl_Position = projectionMatrix * mv;
}
`;

const fragmentShader = /* glsl */ `
#include <common>
uniform float opacity;
in vec3 vColour;

void main() {
  gl_FragColor = vec4(vColour, opacity);
  #include <tonemapping_fragment>
  #include <colorspace_fragment>
}
`;

const OVERLAY_OPACITY = 0.3;
/** The attributes that read the points, and the curls, before, at and after each vertex's. */
const POINT_ATTRIBUTES = ['before', 'position', 'after'];
const CURL_ATTRIBUTES = ['curlBefore', 'curl', 'curlAfter'];

export class HairMesh extends THREE.LineSegments<THREE.BufferGeometry, THREE.ShaderMaterial> {
  /** Strands in the hairstyle. */
  readonly strandCount: number;
  /** Line segments when drawn whole: what a frame's cost grows with (Viewer's thinning). */
  readonly segments: number;
  /** Segments of the first i strands in the index's order (spreadOrder), i = 0..N. */
  private readonly segmentsBefore: Uint32Array;
  /** The points, padded (strandGeometry): what the three point attributes read. */
  private readonly points: THREE.InterleavedBuffer;
  /** Points in the hairstyle (the buffer's, less its padding). */
  private readonly pointCount: number;
  /** The curliness the points were composed at (NaN: not known, so curliness cannot move them). */
  curliness = NaN;
  /** Whether the curl attributes hold the hairstyle's curls (setCurls). */
  private hasCurls = false;

  /**
   * @param points P * 3 strand points, strand after strand, root first (copied).
   * @param offsets N + 1: strand i is points offsets[i] .. offsets[i + 1] - 1.
   */
  constructor(points: Float32Array, private readonly offsets: Uint32Array, colour: THREE.ColorRepresentation) {
    const { geometry, segmentsBefore, buffer } = strandGeometry(points, offsets);
    super(geometry, new THREE.ShaderMaterial({
      lights: true,
      uniforms: THREE.UniformsUtils.merge([
        THREE.UniformsLib.lights,
        { diffuse: { value: new THREE.Color() }, centre: { value: HEAD_CENTRE.clone() }, opacity: { value: 1.0 },
          curlShift: { value: 0 } },
      ]),
      vertexShader,
      fragmentShader,
    }));
    // One program with or without curls (no recompile when they come): without, the curl
    // attributes read as zero.
    Object.assign(this.material.defaultAttributeValues, Object.fromEntries(CURL_ATTRIBUTES.map((name) => [name, [0, 0, 0]])));
    this.strandCount = offsets.length - 1;
    this.segmentsBefore = segmentsBefore;
    this.points = buffer;
    this.pointCount = offsets[this.strandCount];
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
   * counts), composed at `curliness` (NaN: not known): the points replaced and uploaded and drawn
   * as they are, the index and the rest kept.
   */
  setPoints(points: Float32Array, curliness = NaN): void {
    if (points.length !== 3 * this.pointCount) throw new Error(`setPoints needs ${this.pointCount} points, got ${points.length / 3}`);
    (this.points.array as Float32Array).set(points, 3);
    this.curliness = curliness;
    this.material.uniforms.curlShift.value = 0;
    forgetBounds(this.geometry);
    this.points.clearUpdateRanges();
    this.points.needsUpdate = true;
  }

  /**
   * Strands `first`.. in new places (`points`, N_POINTS-long strands' worth of them, as many as
   * it holds): written into the mesh's points, and only their part uploaded.
   */
  setStrands(first: number, points: Float32Array): void {
    const from = 3 * this.offsets[first];
    if (from + points.length > 3 * this.pointCount) {
      throw new Error(`setStrands: ${points.length / 3} points from strand ${first} run past the mesh's ${this.pointCount}`);
    }
    (this.points.array as Float32Array).set(points, 3 + from);
    forgetBounds(this.geometry);
    this.points.addUpdateRange(3 + from, points.length);
    this.points.needsUpdate = true;
  }

  /**
   * The hairstyle's curl offsets at curliness 1 (P * 3, in the points' order; copied), which
   * showCurliness moves the points along; null drops them (other curls to come). float32: 16-bit
   * vertex formats took SwiftShader seconds to upload (converted on the CPU), float32 a tenth.
   */
  setCurls(curl: Float32Array | null): void {
    const geometry = this.geometry;
    for (const name of CURL_ATTRIBUTES) geometry.deleteAttribute(name);
    this.material.uniforms.curlShift.value = 0;
    this.hasCurls = curl !== null;
    if (curl === null) return;
    if (curl.length !== 3 * this.pointCount) throw new Error(`setCurls needs ${this.pointCount} points' curls, got ${curl.length / 3}`);
    setNeighbourAttributes(geometry, CURL_ATTRIBUTES, curl);
  }

  /**
   * Draws the strands at `curliness` from the next frame on: the points moved along the curls by
   * the difference from their own curliness (not kept out of the head again, which the worker's
   * strands are). False, and nothing changed, without curls or a known curliness.
   */
  showCurliness(curliness: number): boolean {
    const shift = curliness - this.curliness;
    if (!this.hasCurls || !Number.isFinite(shift)) return false;
    this.material.uniforms.curlShift.value = shift;
    return true;
  }

  setColour(colour: THREE.ColorRepresentation): void {
    (this.material.uniforms.diffuse.value as THREE.Color).set(colour);
  }

  dispose(): void {
    this.geometry.dispose();
    this.material.dispose();
  }
}

/**
 * Room in the buffer for one point before the first and one after the last: the neighbours'
 * attributes read a point either side of each vertex's, and those reads stay inside the buffer.
 */
const PAD_POINTS = 2;

/**
 * The strands' geometry, its index strand after strand in spreadOrder, the index's segment
 * counts, and the padded buffer of points that position, before and after read.
 */
function strandGeometry(points: Float32Array, offsets: Uint32Array):
  { geometry: THREE.BufferGeometry; segmentsBefore: Uint32Array; buffer: THREE.InterleavedBuffer } {
  const n = offsets.length - 1;
  const count = points.length / 3;
  const geometry = new THREE.BufferGeometry();
  const buffer = setNeighbourAttributes(geometry, POINT_ATTRIBUTES, points);
  const padded = buffer.array as Float32Array;
  // A Uint8 position along the strand and an Int8 colour variation: 14 bytes a point with xyz,
  // which keeps 100,000 strands of 100 points within a browser's buffer budget.
  const along = new Uint8Array(count);
  const variation = new Int8Array(count);
  for (let s = 0; s < n; s++) {
    const first = offsets[s];
    const last = offsets[s + 1] - 1;
    const shade = Math.round(127 * strandVariation(s));
    for (let i = first; i <= last; i++) {
      along[i] = Math.round((255 * (i - first)) / Math.max(last - first, 1));
      variation[i] = shade;
    }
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
  geometry.setAttribute('along', new THREE.BufferAttribute(along, 1, true));
  geometry.setAttribute('variation', new THREE.BufferAttribute(variation, 1, true));
  geometry.setIndex(new THREE.BufferAttribute(index, 1));
  // three's own bounds would read the offset attributes' counts (the padded buffer's) past the
  // points: these read the points alone, when asked for (framing the hair).
  const unpadded = (): Float32Array => padded.subarray(3, 3 + points.length);
  geometry.computeBoundingBox = () => {
    geometry.boundingBox = bounds(unpadded(), geometry.boundingBox ?? new THREE.Box3());
  };
  geometry.computeBoundingSphere = () => {
    const box = bounds(unpadded(), new THREE.Box3());
    geometry.boundingSphere = box.isEmpty() ? new THREE.Sphere() : box.getBoundingSphere(new THREE.Sphere());
  };
  return { geometry, segmentsBefore, buffer };
}

/**
 * `values` (P * 3, copied) padded by PAD_POINTS into one buffer that the three attributes
 * `names` read at the point before, at and after each vertex's.
 */
function setNeighbourAttributes(geometry: THREE.BufferGeometry, names: readonly string[], values: Float32Array): THREE.InterleavedBuffer {
  const padded = new Float32Array(values.length + 3 * PAD_POINTS);
  padded.set(values, 3);
  const buffer = new THREE.InterleavedBuffer(padded, 3);
  names.forEach((name, i) => geometry.setAttribute(name, new THREE.InterleavedBufferAttribute(buffer, 3, 3 * i)));
  return buffer;
}

/** The points moved: bounds are worked out again when next asked for. */
function forgetBounds(geometry: THREE.BufferGeometry): void {
  geometry.boundingBox = null;
  geometry.boundingSphere = null;
}

/** `box` made the bounds of P * 3 points. */
function bounds(points: Float32Array, box: THREE.Box3): THREE.Box3 {
  box.makeEmpty();
  const { min, max } = box;
  for (let i = 0; i < points.length; i += 3) {
    const x = points[i];
    const y = points[i + 1];
    const z = points[i + 2];
    if (x < min.x) min.x = x;
    if (x > max.x) max.x = x;
    if (y < min.y) min.y = y;
    if (y > max.y) max.y = y;
    if (z < min.z) min.z = z;
    if (z > max.z) max.z = z;
  }
  return box;
}

/** A fixed pseudo-random value in [-1, 1] per strand index, so a hairstyle always looks the same. */
function strandVariation(strand: number): number {
  let h = Math.imul(strand ^ 0x9e3779b9, 0x85ebca6b);
  h = Math.imul(h ^ (h >>> 13), 0xc2b2ae35);
  h ^= h >>> 16;
  return (h >>> 0) / 0x7fffffff - 1;
}
