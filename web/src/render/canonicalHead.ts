// Where the canonical head is (docs/head.md): the frame every generated hairstyle lives in.
import * as THREE from 'three';

/** The head's extents, metres. */
export const HEAD_MIN: Readonly<THREE.Vector3> = new THREE.Vector3(-0.116, 1.548, -0.120);
export const HEAD_MAX: Readonly<THREE.Vector3> = new THREE.Vector3(0.114, 1.887, 0.137);
export const HEAD_CENTRE: Readonly<THREE.Vector3> = HEAD_MIN.clone().add(HEAD_MAX).multiplyScalar(0.5);
