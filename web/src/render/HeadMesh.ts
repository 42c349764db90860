// The canonical head of the model package (head.obj, metres, +Y up, face toward +Z).
import * as THREE from 'three';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import { mergeVertices } from 'three/examples/jsm/utils/BufferGeometryUtils.js';
import { download, fetchOk, verify } from '../worker/packageFiles';
import { parseManifest } from '../worker/pipeline';

const SKIN = 0xd8a78c;

export class HeadMesh extends THREE.Mesh<THREE.BufferGeometry, THREE.MeshStandardMaterial | THREE.MeshLambertMaterial> {
  private readonly standard: THREE.MeshStandardMaterial;
  /** Diffuse only, for a software renderer (setDiffuseOnly): a third cheaper a frame there. */
  private readonly lambert = new THREE.MeshLambertMaterial({ color: SKIN });

  /**
   * The package's head, fetched by the page itself (not by the generation worker, so that it is
   * drawn while the worker loads the models) and checked against manifest.json like every other
   * package file.
   * @param models absolute URL of the model package folder, ending in '/'.
   */
  static async load(models: URL): Promise<HeadMesh> {
    const manifest = parseManifest(await (await fetchOk(new URL('manifest.json', models))).json());
    const file = manifest.head.file;
    const bytes = await download(new URL(file, models));
    await verify(manifest, file, bytes);
    return HeadMesh.parse(new TextDecoder().decode(bytes), file);
  }

  /** The head of an OBJ file's text, which holds it alone. */
  static parse(text: string, name: string): HeadMesh {
    const group = new OBJLoader().parse(text);
    const meshes = group.children.filter((child): child is THREE.Mesh => child instanceof THREE.Mesh);
    if (meshes.length !== 1) throw new Error(`${name}: expected one head mesh, found ${meshes.length}`);
    // OBJLoader gives each mesh a default material; the head has its own.
    for (const material of [meshes[0].material].flat()) material.dispose();
    // OBJLoader gives three vertices a triangle; shared ones are a third as many to shade, which
    // on a software renderer takes a frame's head from about 48 to 32 ms.
    const geometry = mergeVertices(meshes[0].geometry);
    meshes[0].geometry.dispose();
    return new HeadMesh(geometry);
  }

  private constructor(geometry: THREE.BufferGeometry) {
    const standard = new THREE.MeshStandardMaterial({ color: SKIN, roughness: 0.7, metalness: 0 });
    super(geometry, standard);
    this.standard = standard;
  }

  /**
   * Diffuse skin (no sheen) where frames are drawn on the CPU (Viewer.software): the head is most
   * of a frame's fixed cost there, which a slider's first frame pays.
   */
  setDiffuseOnly(on: boolean): void {
    this.material = on ? this.lambert : this.standard;
  }

  dispose(): void {
    this.geometry.dispose();
    this.standard.dispose();
    this.lambert.dispose();
  }
}
