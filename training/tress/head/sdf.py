"""The canonical head: a procedural signed-distance field.

Frame (USC-HairSalon): metres, +Y up, face toward +Z. The head spans x -0.116..0.114,
y 1.548..1.887, z -0.120..0.137 and hair roots lie between y 1.689 and 1.887.

`Head` is a few ellipsoids and a neck cylinder joined by polynomial smooth-min, symmetric about
the plane x = x_c; tress.head.scalp maps its scalp to uv. docs/head.md gives the parameters,
formulas and measured errors.

Shape letters: M query points, V mesh vertices, F mesh faces.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
from skimage.measure import marching_cubes

from tress.atomic import write_text

Vec3 = tuple[float, float, float]


# ---------------------------------------------------------------------------------- primitives
# Primitives take coordinate columns (x, y, z) already moved into their own frame: separate
# contiguous arrays keep the field, evaluated millions of times by the scalp map, fast.
def _ellipsoid(x: np.ndarray, y: np.ndarray, z: np.ndarray, radii: Vec3) -> np.ndarray:
    """Near-exact ellipsoid distance k0 (k0 - 1) / k1 (Inigo Quilez), (M,).

    k0 = |q / r| is the implicit; dividing k0 - 1 by its gradient magnitude k1 / k0 makes it a
    first-order distance, exact on the surface, so blends and Newton steps behave metrically.
    """
    ia, ib, ic = (1.0 / r for r in radii)
    u, v, w = x * ia, y * ib, z * ic
    k0 = np.sqrt(u * u + v * v + w * w)
    u, v, w = u * ia, v * ib, w * ic
    k1 = np.sqrt(u * u + v * v + w * w)
    return k0 * (k0 - 1.0) / np.maximum(k1, 1e-12)


def _plate(x: np.ndarray, y: np.ndarray, z: np.ndarray, half_size: tuple[float, float],
           corner: float, thickness: float) -> np.ndarray:
    """Exact distance to a rounded plate normal to x, (M,).

    The plate is every point within `thickness` of a flat rounded rectangle A in the yz plane
    (half sizes (height, width), corner radius `corner`). A is convex, so dist(p, A) - thickness
    is the exact signed distance inside and out: the rim is a round bead of radius `thickness`,
    where a thin ellipsoid's sharp rim would spoil the distance near it.
    """
    ey = np.abs(y) - (half_size[0] - corner)
    ez = np.abs(z) - (half_size[1] - corner)
    in_plane = (np.hypot(np.maximum(ey, 0.0), np.maximum(ez, 0.0))
                + np.minimum(np.maximum(ey, ez), 0.0) - corner)
    return np.hypot(np.maximum(in_plane, 0.0), x) - thickness


def _capped_cylinder(x: np.ndarray, y: np.ndarray, z: np.ndarray, radius: float,
                     half_height: float) -> np.ndarray:
    """Exact distance to a cylinder along y with flat ends, centred at the origin, (M,)."""
    d_r = np.hypot(x, z) - radius
    d_y = np.abs(y) - half_height
    outside = np.hypot(np.maximum(d_r, 0.0), np.maximum(d_y, 0.0))
    return np.minimum(np.maximum(d_r, d_y), 0.0) + outside


def _smin(a: np.ndarray, b: np.ndarray, k: float) -> np.ndarray:
    """Polynomial smooth minimum (union): a fillet of width k where the two surfaces meet."""
    h = np.maximum(k - np.abs(a - b), 0.0)
    return np.minimum(a, b) - h * h * (0.25 / k)


def _smax(a: np.ndarray, b: np.ndarray, k: float) -> np.ndarray:
    """Polynomial smooth maximum: with b = -shape it carves the shape out with a fillet."""
    return -_smin(-a, -b, k)


def _rotate(a: np.ndarray, b: np.ndarray, degrees: float) -> tuple[np.ndarray, np.ndarray]:
    """Coordinates (a, b) in a frame turned by `degrees` in the ab plane (a toward b)."""
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    return c * a + s * b, c * b - s * a


def check_points(points, name: str = "points") -> np.ndarray:
    points = np.asarray(points, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"Expected {name} of shape (M, 3), got {np.shape(points)}")
    return points


# ---------------------------------------------------------------------------------- head
@dataclass(frozen=True)
class HeadMesh:
    """A triangle mesh of the head.

    vertices: (V, 3) float32 metres.  faces: (F, 3) int32, counter-clockwise seen from outside.
    normals:  (V, 3) float32 unit outward normals.
    """

    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray

    def write_obj(self, path: str | os.PathLike) -> None:
        """Write a Wavefront OBJ (v, vn, f v//vn), atomically: temp file then os.replace."""
        lines = [f"# Tress canonical head: {len(self.vertices)} vertices, {len(self.faces)} faces"]
        lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in self.vertices]
        lines += [f"vn {x:.5f} {y:.5f} {z:.5f}" for x, y, z in self.normals]
        lines += [f"f {a}//{a} {b}//{b} {c}//{c}" for a, b, c in self.faces + 1]
        write_text(path, "\n".join(lines) + "\n")


@dataclass(frozen=True)
class Head:
    """A smooth signed-distance head, symmetric about the plane x = x_c.

    field (cheap implicit), sdf (metric signed distance), normal, project, mirror_x, and mesh
    (marching cubes) take and give float64 metres.

    Every centre is (y, z) on the symmetry plane unless noted; radii are (x, y, z) semi-axes in
    metres. Defaults are fitted to the USC-HairSalon head extents (see module docstring).
    """

    x_c: float = -0.001  # symmetry plane: centre of the x extents -0.116..0.114
    # Cranium: the crown (top, y 1.887) and the back of the head (z -0.120).
    cranium_centre: tuple[float, float] = (1.772, -0.006)
    cranium_radii: Vec3 = (0.093, 0.115, 0.114)
    # Face and jaw: the chin (bottom, about y 1.625) and the mouth.
    face_centre: tuple[float, float] = (1.695, 0.030)
    face_radii: Vec3 = (0.068, 0.078, 0.080)
    face_blend: float = 0.030
    # Brow ridge across the forehead, above the eyes.
    brow_centre: tuple[float, float] = (1.740, 0.087)
    brow_radii: Vec3 = (0.060, 0.016, 0.025)
    brow_blend: float = 0.015
    # Eye sockets: a mirrored pair of spheres carved out under the brow.
    eye_centre: Vec3 = (0.034, 1.722, 0.104)  # x is the offset from the symmetry plane
    eye_radius: float = 0.016
    eye_blend: float = 0.012
    # Nose, pitched forward at the tip; the tip is the front extent z 0.137.
    nose_centre: tuple[float, float] = (1.704, 0.112)
    nose_radii: Vec3 = (0.013, 0.030, 0.024)
    nose_pitch: float = -20.0  # degrees about +X: the bridge leans back toward the brow
    nose_blend: float = 0.010
    # Ears: a mirrored pair of rounded plates, yawed so the back edge stands off the head; their
    # outer edges are the x extents.
    ear_centre: Vec3 = (0.1025, 1.714, -0.012)  # x is the offset from the symmetry plane
    ear_size: tuple[float, float] = (0.024, 0.009)  # half height, half width of the flat core
    ear_corner: float = 0.009  # corner radius of the flat core
    ear_thickness: float = 0.008  # half thickness: the rim is a bead of this radius
    ear_yaw: float = 30.0  # degrees about +Y
    ear_blend: float = 0.020
    # Neck: a vertical cylinder whose flat bottom is the y extent 1.548.
    neck_axis_z: float = -0.024
    neck_radius: float = 0.056
    neck_y: tuple[float, float] = (1.548, 1.720)
    neck_blend: float = 0.030

    # ------------------------------------------------------------------ field
    def field(self, points) -> np.ndarray:
        """(M,) float64 implicit value: zero on the surface, negative inside, roughly metres.

        Cheap (one pass over the primitives) but only approximately a distance: |gradient| < 1
        in the smooth-min fillets. `sdf` measures the distance properly.
        """
        p = check_points(points)
        x = p[:, 0] - self.x_c  # local frame: the symmetry plane is x = 0
        y, z = np.ascontiguousarray(p[:, 1]), np.ascontiguousarray(p[:, 2])
        # |x| folds each mirrored pair onto one primitive, so the head is exactly symmetric.
        ax = np.abs(x)
        (cy, cz), (fy, fz), (by, bz) = self.cranium_centre, self.face_centre, self.brow_centre
        cranium = _ellipsoid(x, y - cy, z - cz, self.cranium_radii)
        face = _ellipsoid(x, y - fy, z - fz, self.face_radii)
        brow = _ellipsoid(x, y - by, z - bz, self.brow_radii)
        ex, ey, ez = self.eye_centre
        eyes = np.sqrt((ax - ex) ** 2 + (y - ey) ** 2 + (z - ez) ** 2) - self.eye_radius
        # The nose turns in the yz plane: its long axis leans back toward the brow.
        ny, nz = _rotate(y - self.nose_centre[0], z - self.nose_centre[1], self.nose_pitch)
        nose = _ellipsoid(x, ny, nz, self.nose_radii)
        f = _smin(cranium, face, self.face_blend)
        f = _smin(f, brow, self.brow_blend)
        f = _smax(f, -eyes, self.eye_blend)
        f = _smin(f, nose, self.nose_blend)
        f = _smin(f, self._ears(ax, y, z), self.ear_blend)
        y_lo, y_hi = self.neck_y
        neck = _capped_cylinder(x, y - 0.5 * (y_lo + y_hi), z - self.neck_axis_z,
                                self.neck_radius, 0.5 * (y_hi - y_lo))
        return _smin(f, neck, self.neck_blend)

    def ear_distance(self, points) -> np.ndarray:
        """(M,) float64 exact signed distance to the nearer ear plate alone (no blend)."""
        p = check_points(points)
        return self._ears(np.abs(p[:, 0] - self.x_c), p[:, 1], p[:, 2])

    def _ears(self, ax: np.ndarray, y: np.ndarray, z: np.ndarray) -> np.ndarray:
        """ear_distance of columns already in the field's frame: ax = |x - x_c|, y, z."""
        ex, ey, ez = self.ear_centre
        # Yaw about +Y turns the plate's normal (x) toward -z: the back edge stands off the head.
        px, pz = _rotate(ax - ex, z - ez, -self.ear_yaw)
        return _plate(px, y - ey, pz, self.ear_size, self.ear_corner, self.ear_thickness)

    def field_and_gradient(self, points, eps: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
        """(M,) field and (M, 3) gradient by central differences, in one batched evaluation."""
        p = check_points(points)
        offsets = np.concatenate([np.zeros((1, 3)), eps * np.eye(3), -eps * np.eye(3)])
        values = self.field((p[None] + offsets[:, None]).reshape(-1, 3)).reshape(7, -1)
        return values[0], (values[1:4] - values[4:7]).T / (2 * eps)

    def sdf(self, points) -> np.ndarray:
        """(M,) float64 signed distance in metres, negative inside; (M, 3) points.

        The distance along the gradient line to the zero set: the first-order estimate
        s = field / |grad field|, then secant steps on s -> field(p - s n). The first-order
        estimate alone errs by up to 0.2 mm at 2 mm from the ear fillets (the blends bend the
        field); the secant steps bring that under 0.1 mm (docs/head.md).
        """
        p = check_points(points)
        return self._line_distance(p, *self.field_and_gradient(p))[0]

    def _line_distance(self, p: np.ndarray, f: np.ndarray, g: np.ndarray,
                       secant_steps: int = 2) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M,) signed distance s along the unit gradient n from p to the zero set, (M, 3) n,
        and (M,) the field where that lands."""
        norm = np.maximum(np.linalg.norm(g, axis=1), 1e-12)
        n = g / norm[:, None]
        s0, f0 = np.zeros(len(p)), f
        s1 = f / norm
        f1 = self.field(p - s1[:, None] * n)
        for _ in range(secant_steps):
            slope = f1 - f0
            safe = np.abs(slope) > 1e-15
            s2 = np.where(safe, s1 - f1 * (s1 - s0) / np.where(safe, slope, 1.0), s1)
            f2 = self.field(p - s2[:, None] * n)
            # Keep a step only where it lands closer to the surface (far from the head the
            # gradient line can miss it, and the first-order value is the better answer).
            better = np.abs(f2) < np.abs(f1)
            s0, f0 = np.where(better, s1, s0), np.where(better, f1, f0)
            s1, f1 = np.where(better, s2, s1), np.where(better, f2, f1)
        return s1, n, f1

    def normal(self, points) -> np.ndarray:
        """(M, 3) float64 unit outward normal (normalised gradient) at (M, 3) points."""
        _, g = self.field_and_gradient(points)
        return g / np.maximum(np.linalg.norm(g, axis=1, keepdims=True), 1e-12)

    def project(self, points, max_iter: int = 10) -> np.ndarray:
        """(M, 3) float64 surface points of (M, 3) points, |field| < 1e-12.

        Each point descends its gradient line (a Newton step s = sdf along the normal, the
        same line `sdf` measures). Within a few millimetres of the head that is the closest
        point; far away the line can miss the head, so the step repeats on the points still
        off the surface.
        """
        q = check_points(points).copy()
        active = np.arange(len(q))
        for _ in range(max_iter):
            s, n, landed = self._line_distance(q[active], *self.field_and_gradient(q[active]),
                                               secant_steps=4)
            q[active] -= s[:, None] * n
            active = active[np.abs(landed) > 1e-12]
            if not len(active):
                break
        return q

    def mirror_x(self, points) -> np.ndarray:
        """(M, 3) float64 points reflected about the symmetry plane x = x_c."""
        p = check_points(points).copy()
        p[:, 0] = 2.0 * self.x_c - p[:, 0]
        return p

    # ------------------------------------------------------------------ geometry
    @property
    def crown_centre(self) -> np.ndarray:
        """(3,) float64 cranium centre: the origin of the scalp map's rays."""
        return np.array([self.x_c, *self.cranium_centre])

    @property
    def bounds(self) -> np.ndarray:
        """(2, 3) float64 box that contains the head, with a margin for meshing.

        A loose box from the primitives' centres and largest radii: smooth-min grows a surface
        by at most k/4 and carving only removes, so 1.5 cm past them covers every blend.
        """
        ear_reach = self.ear_centre[0] + self.ear_thickness + max(self.ear_size)
        lo = np.array([-ear_reach, self.neck_y[0],
                       self.cranium_centre[1] - self.cranium_radii[2]]) - 0.015
        hi = np.array([ear_reach, self.cranium_centre[0] + self.cranium_radii[1],
                       self.nose_centre[1] + max(self.nose_radii)]) + 0.015
        shift = np.array([self.x_c, 0.0, 0.0])
        return np.stack([lo + shift, hi + shift])

    def mesh(self, resolution: int = 128) -> HeadMesh:
        """Marching-cubes mesh of the zero level set, `resolution` voxels along the longest side.

        About 36k vertices at 128; faces wind counter-clockwise seen from outside.
        """
        if resolution < 8:
            raise ValueError(f"Expected a resolution of at least 8 voxels, got {resolution}")
        lo, hi = self.bounds
        step = float((hi - lo).max()) / resolution
        counts = np.ceil((hi - lo) / step).astype(int) + 1
        axes = [lo[i] + step * np.arange(counts[i]) for i in range(3)]
        nx, ny, nz = (len(a) for a in axes)
        volume = np.empty((nx, ny, nz))
        yz = np.stack(np.meshgrid(axes[1], axes[2], indexing="ij"), axis=-1).reshape(-1, 2)
        for i, x in enumerate(axes[0]):  # one x slab at a time bounds the memory
            slab = np.column_stack([np.full(len(yz), x), yz])
            volume[i] = self.field(slab).reshape(ny, nz)
        verts, faces, _, _ = marching_cubes(volume, 0.0, spacing=(step,) * 3,
                                            allow_degenerate=False)
        verts = verts + lo
        return HeadMesh(verts.astype(np.float32), faces.astype(np.int32),
                        self.normal(verts).astype(np.float32))


CANONICAL_HEAD = Head()
# In front of the face, below the hairline: the canonical head's face between the temples, from
# above the brows to the chin (docs/head.md: hairline y 1.80, brows 1.74, chin 1.62; the brow
# ridge's front z 0.112, the cheeks' about 0.07), the place hair hangs over the eyes.
FACE_BOX = ((-0.061, 1.62, 0.07), (0.059, 1.78, 0.25))  # (x, y, z) low and high corners, metres
SKIN_CLEARANCE = 0.001  # metres hair keeps above the skin: it lies on the scalp, not in it
#   (grooming, conforming and keep-out all keep it; it covers the head grid's error)
