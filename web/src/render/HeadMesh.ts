// The canonical head of the model package (head.obj, metres, +Y up, face toward +Z).
import * as THREE from 'three';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';

const SKIN = 0xd8a78c;

export class HeadMesh extends THREE.Mesh<THREE.BufferGeometry, THREE.MeshStandardMaterial> {
  static async load(url: string): Promise<HeadMesh> {
    const group = await new OBJLoader().loadAsync(url);
    const meshes = group.children.filter((child): child is THREE.Mesh => child instanceof THREE.Mesh);
    if (meshes.length !== 1) throw new Error(`${url}: expected one head mesh, found ${meshes.length}`);
    // OBJLoader gives each mesh a default material; the head has its own.
    for (const material of [meshes[0].material].flat()) material.dispose();
    return new HeadMesh(meshes[0].geometry);
  }

  private constructor(geometry: THREE.BufferGeometry) {
    super(geometry, new THREE.MeshStandardMaterial({ color: SKIN, roughness: 0.7, metalness: 0 }));
  }

  dispose(): void {
    this.geometry.dispose();
    this.material.dispose();
  }
}
