"""The canonical head and its area-preserving scalp UV map.

Frame (USC-HairSalon): metres, +Y up, face toward +Z. The head spans x -0.116..0.114,
y 1.548..1.887, z -0.120..0.137 and hair roots lie between y 1.689 and 1.887.

`Head` is a procedural signed-distance head: a few ellipsoids and a neck cylinder joined by
polynomial smooth-min, symmetric about the plane x = x_c. `ScalpMap` maps the scalp to uv in
[0, 1]^2 with exactly preserved area (a Lambert azimuthal equal-area map about the crown, corrected
for the head's shape), and back. docs/head.md gives the parameters, formulas and measured errors.

Shape letters: M query points, V mesh vertices, F mesh faces.
"""
from __future__ import annotations

import functools
import os
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator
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

        About 0.3 s and 36k vertices at 128; faces wind counter-clockwise seen from outside.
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


# ---------------------------------------------------------------------------------- scalp map
# The hairline: (angle from the face direction around the crown axis in degrees, height y in
# metres of the lowest scalp point at that azimuth). Symmetric by construction (the angle is
# unsigned), monotone-cubic (PCHIP) in between, so it never overshoots the control heights.
HAIRLINE: tuple[tuple[float, float], ...] = (
    (0.0, 1.800),    # centre of the forehead, about 6.5 cm above the brows
    (35.0, 1.792),
    (58.0, 1.760),   # temples
    (72.0, 1.712),   # sideburns, in front of the ears
    (92.0, 1.700),   # under the ears: cut back by EAR_CLEARANCE, so only the ears' shape counts
    (125.0, 1.690),  # behind the ears
    (180.0, 1.690),  # nape
)
SKIN_CLEARANCE = 0.001  # metres hair keeps above the skin: it lies on the scalp, not in it
#   (grooming, collision, conforming and keep-out all keep it; it covers the head grid's error)
EAR_CLEARANCE = 0.012  # metres of bare skin kept around each ear
UV_MARGIN = 0.01  # uv kept free around the scalp's bounding box


@dataclass(frozen=True)
class ScalpPoints:
    """Surface points from the scalp map's inverse.

    points:  (M, 3) float64 metres, on the head surface (|field| < 1e-9).
    normals: (M, 3) float64 unit outward normals.
    """

    points: np.ndarray
    normals: np.ndarray


@dataclass(frozen=True)
class AreaDistortion:
    """Surface area of uv grid cells inside the scalp over their uv area, times a global factor.

    ratio: (grid, grid) float64, NaN for cells not fully inside the scalp; ratio[i, j] is the
    cell u in [i, i + 1) / grid, v in [j, j + 1) / grid. 1 everywhere means equal area.
    """

    grid: int
    n_cells: int
    min: float
    max: float
    mean: float
    std: float
    ratio: np.ndarray

    def __repr__(self) -> str:
        return (f"AreaDistortion(grid={self.grid}, cells={self.n_cells}, min={self.min:.5f}, "
                f"max={self.max:.5f}, mean={self.mean:.5f}, std={self.std:.5f})")


def _check_uv(uv) -> np.ndarray:
    uv = np.asarray(uv, dtype=np.float64)
    if uv.ndim != 2 or uv.shape[1] != 2:
        raise ValueError(f"Expected uv of shape (M, 2), got {np.shape(uv)}")
    return uv


class ScalpMap:
    """Exactly area-preserving map between the scalp and uv in [0, 1]^2.

    A Lambert azimuthal equal-area map about the crown, corrected for the head's shape. Rays
    leave the cranium centre c in direction w(theta, phi) = (sin t cos p, cos t, sin t sin p):
    theta is the polar angle from the crown axis +Y, phi the azimuth (0 toward +x, pi/2 toward
    the face). The head is star-shaped from c over the scalp, so each ray meets it once, at
    radius r(theta, phi). The surface area element is

        dA = r^2 / cos(alpha) sin(theta) dtheta dphi,   alpha = angle(surface normal, w).

    With q(theta, phi) = rho^2 = 2 int_0^theta r^2 / cos(alpha) sin(theta') dtheta' (fixed phi),
    the plane map (theta, phi) -> rho (cos phi, sin phi) has Jacobian rho drho/dtheta =
    dq/dtheta / 2 = dA / (dtheta dphi): it is equal-area, whatever phi does (for a sphere of
    radius R, rho = 2 R sin(theta / 2), Lambert's map). Finally uv = origin + s rho (cos phi,
    sin phi), with one global s and origin (0.5, o_v) fitting the scalp's bounding box into
    [UV_MARGIN, 1 - UV_MARGIN]^2 (the scalp fills ~3/4 of the square; the face maps outside it);
    so u grows toward +x, v toward the face, and 1 uv unit of area is 1 / s^2 square metres
    everywhere.

    Discretely, r is tabulated on n_phi x n_theta rays and q integrated by the trapezoid rule;
    q (not rho) is interpolated bilinearly, so each table cell's uv area is exactly the
    trapezoid estimate of its surface area. For a given phi the blend of its two table columns
    is piecewise linear in theta on the same knots, so `from_uv` inverts `to_uv` exactly. The
    table is built for x >= x_c and mirrored, so mirroring a point maps u to 1 - u.

    The scalp (`is_scalp`) is the part of the cap above the hairline: per azimuth, the first
    theta where the surface drops below HAIRLINE's height or comes within EAR_CLEARANCE of an
    ear. It is a closed curve rho_h(phi) in uv, symmetric in u.

    Attributes: theta (n_theta,) and phi (n_phi,) table knots in radians; r (n_phi, n_theta)
    ray radii and q (n_phi, n_theta) rho^2, both metres; scale s (uv per metre of rho); origin
    (2,) the crown's uv; centre (3,) the cranium centre c.
    """

    def __init__(self, head: Head = CANONICAL_HEAD, *, n_theta: int = 512, n_phi: int = 256,
                 theta_max: float = 140.0, hairline=HAIRLINE,
                 ear_clearance: float = EAR_CLEARANCE) -> None:
        if n_phi % 4 or n_phi < 8 or n_theta < 8:
            raise ValueError(f"Expected n_phi a multiple of 4 (so the table mirrors onto itself) "
                             f"and at least 8 knots each, got n_phi={n_phi}, n_theta={n_theta}")
        if not 90.0 < theta_max < 180.0:
            raise ValueError(f"Expected theta_max in degrees between 90 and 180, got {theta_max}")
        self.head = head
        self.centre = head.crown_centre
        self.theta = np.linspace(0.0, np.radians(theta_max), n_theta)  # (n_theta,) knots
        self.phi = -np.pi + 2 * np.pi * np.arange(n_phi) / n_phi  # (n_phi,) knots, mirror-closed
        self._r_max = float(np.linalg.norm(head.bounds - self.centre, axis=1).max())
        self.r = self._tabulate_radius()  # (n_phi, n_theta) metres
        points = self._ray_points(*self._knots(), self.r.ravel())  # (n_phi * n_theta, 3)
        # cos(alpha) on the traced half, mirrored like r: the normals are the costly part.
        half, mirror = self._half_columns(), self._mirror_columns()
        on_half = points.reshape(n_phi, n_theta, 3)[half].reshape(-1, 3)
        rays = (on_half - self.centre) / self.r[half].reshape(-1, 1)
        cos_alpha = np.empty(self.r.shape)
        cos_alpha[half] = np.einsum("ij,ij->i", head.normal(on_half), rays).reshape(-1, n_theta)
        cos_alpha[mirror[half]] = cos_alpha[half]
        # Grazing rays (silhouettes at the ears and nose, never on the scalp) would blow the
        # density up; the clamp only touches those.
        density = self.r ** 2 * np.sin(self.theta) / np.maximum(cos_alpha, 0.1)
        steps = 0.5 * (density[:, 1:] + density[:, :-1]) * np.diff(self.theta)
        self.q = 2.0 * np.concatenate([np.zeros((n_phi, 1)), np.cumsum(steps, axis=1)], axis=1)
        self._hairline_q = self._tabulate_hairline(points, hairline, ear_clearance)  # (n_phi,)
        # Fit the scalp (not the whole cap) into the unit square: the model's uv grids then
        # spend 3/4 of their cells on skin that grows hair instead of under a third.
        rho = np.sqrt(self._hairline_q)
        x, y = rho * np.cos(self.phi), rho * np.sin(self.phi)
        self.scale = (1 - 2 * UV_MARGIN) / max(np.ptp(x), np.ptp(y))  # s: uv per metre of rho
        # u = 0.5 on the symmetry plane exactly (mirroring maps u to 1 - u); v centres the scalp.
        self.origin = np.array([0.5, 0.5 - self.scale * (y.max() + y.min()) / 2])

    # ------------------------------------------------------------------ forward and inverse
    @property
    def area_per_uv(self) -> float:
        """Square metres of scalp per unit of uv area (the same everywhere)."""
        return 1.0 / self.scale ** 2

    def to_uv(self, points) -> np.ndarray:
        """(M, 2) float64 uv of (M, 3) points, by their direction from the cranium centre.

        Points off the surface map like the surface point on their ray; points below the cap
        (theta > theta_max) map onto its rim.
        """
        d = check_points(points) - self.centre
        theta = np.arccos(np.clip(d[:, 1] / np.maximum(np.linalg.norm(d, axis=1), 1e-300), -1, 1))
        phi = np.arctan2(d[:, 2], d[:, 0])
        rho = np.sqrt(self._lookup(self.q, theta, phi))
        return self._uv(rho, phi)

    def from_uv(self, uv) -> ScalpPoints:
        """Surface points and normals of (M, 2) uv; the exact inverse of `to_uv`.

        The surface point on the ray at (theta, phi) is found by a bracketed root search on the
        field along the ray (|field| < 1e-12). uv outside the cap's disk maps onto its rim.
        About 0.5 s per 100k uv.
        """
        phi, q = self._polar(_check_uv(uv))
        j0, j1, t = self._phi_weights(phi)
        # Vectorised binary search for the knot interval of q in the blended column, which is
        # increasing in theta (the area density is positive): O(M log n_theta) time, O(M) memory.
        lo = np.zeros(len(q), np.int64)
        hi = np.full(len(q), len(self.theta) - 1, np.int64)
        blend = lambda i: (1 - t) * self.q[j0, i] + t * self.q[j1, i]  # noqa: E731
        while np.any(hi - lo > 1):
            mid = (lo + hi) // 2
            below = blend(mid) <= q
            lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
        q_lo, q_hi = blend(lo), blend(lo + 1)
        tau = np.clip((q - q_lo) / (q_hi - q_lo), 0.0, 1.0)
        theta = self.theta[lo] + tau * self._dtheta
        guess = (1 - t) * ((1 - tau) * self.r[j0, lo] + tau * self.r[j0, lo + 1]) + t * (
            (1 - tau) * self.r[j1, lo] + tau * self.r[j1, lo + 1])
        points = self._ray_points(theta, phi, self._hit(theta, phi, guess))
        return ScalpPoints(points, self.head.normal(points))

    def is_scalp(self, uv) -> np.ndarray:
        """(M,) bool: True where (M, 2) uv lies inside the hairline (where hair grows)."""
        phi, q = self._polar(_check_uv(uv))
        j0, j1, t = self._phi_weights(phi)
        return q <= (1 - t) * self._hairline_q[j0] + t * self._hairline_q[j1]

    def coverage(self, size: int, sub: int = 8) -> np.ndarray:
        """(size, size) float32 share of each uv cell inside the hairline, rows v and columns u
        (the density maps' layout), from sub x sub points a cell: the weight generation puts on a
        cell's root density, so roots land on the scalp."""
        t = (np.arange(size * sub) + 0.5) / (size * sub)
        u, v = np.meshgrid(t, t)  # (S sub, S sub): rows v, columns u
        inside = self.is_scalp(np.stack([u.ravel(), v.ravel()], 1)).reshape(size, sub, size, sub)
        return inside.mean(axis=(1, 3)).astype(np.float32)

    def hairline_uv(self) -> np.ndarray:
        """(n_phi + 1, 2) float64 closed polyline of the hairline in uv."""
        rho = np.sqrt(np.append(self._hairline_q, self._hairline_q[0]))
        phi = np.append(self.phi, self.phi[0] + 2 * np.pi)
        return self._uv(rho, phi)

    # ------------------------------------------------------------------ distortion
    def area_distortion(self, grid: int = 64, *, sub: int = 4,
                        lambert: bool = False) -> AreaDistortion:
        """Surface area of each uv cell fully inside the scalp over its uv area x area_per_uv.

        Each cell is split into sub x sub quads, mapped to the surface by `from_uv`; a quad's
        area is half the cross product of its diagonals. With lambert=True the same is measured
        for the plain spherical-direction Lambert map rho = 2 sin(theta / 2) about the same
        centre (scaled to the same cap), whose global factor is fitted to its scalp cells.
        """
        n = grid * sub
        axis = np.arange(n + 1) / n
        uv = np.stack(np.meshgrid(axis, axis, indexing="ij"), axis=-1).reshape(-1, 2)
        if lambert:
            phi, q = self._polar(uv)
            s = 0.5 / (2 * np.sin(self.theta[-1] / 2))  # the same cap fills [0, 1]^2
            theta = 2 * np.arcsin(np.minimum(np.sqrt(q) * self.scale / s / 2, 1.0))
            guess = self._lookup(self.r, theta, phi)
            points = self._ray_points(theta, phi, self._hit(theta, phi, guess))
        else:
            points = self.from_uv(uv).points
        inside = self.is_scalp(self.to_uv(points)).reshape(n + 1, n + 1)
        p = points.reshape(n + 1, n + 1, 3)
        diagonals = np.cross(p[1:, 1:] - p[:-1, :-1], p[:-1, 1:] - p[1:, :-1])
        quads = 0.5 * np.linalg.norm(diagonals, axis=-1)
        cells = quads.reshape(grid, sub, grid, sub).sum(axis=(1, 3))
        quad_in = inside[1:, 1:] & inside[:-1, :-1] & inside[1:, :-1] & inside[:-1, 1:]
        cell_in = quad_in.reshape(grid, sub, grid, sub).all(axis=(1, 3))
        uv_area = 1.0 / grid ** 2
        factor = cells[cell_in].sum() / (uv_area * cell_in.sum()) if lambert else self.area_per_uv
        ratio = np.where(cell_in, cells / (uv_area * factor), np.nan)
        kept = ratio[cell_in]
        return AreaDistortion(grid, int(cell_in.sum()), float(kept.min()), float(kept.max()),
                              float(kept.mean()), float(kept.std()), ratio)

    # ------------------------------------------------------------------ tables
    @property
    def _dtheta(self) -> float:
        return float(self.theta[1] - self.theta[0])

    def _knots(self) -> tuple[np.ndarray, np.ndarray]:
        """Flattened (n_phi * n_theta,) theta and phi of every table knot, phi-major."""
        phi, theta = np.meshgrid(self.phi, self.theta, indexing="ij")
        return theta.ravel(), phi.ravel()

    def _mirror_columns(self) -> np.ndarray:
        """(n_phi,) index of each phi column's mirror image phi -> pi - phi."""
        n = len(self.phi)
        return (n // 2 - np.arange(n)) % n

    def _half_columns(self) -> np.ndarray:
        """Indices of the phi columns in [-pi/2, pi/2]: back, through +x, to the face."""
        n = len(self.phi)
        return np.arange(n // 4, 3 * n // 4 + 1)

    def _tabulate_radius(self) -> np.ndarray:
        """(n_phi, n_theta) ray radii, traced for phi in [-pi/2, pi/2] (x >= x_c) and mirrored."""
        n_phi = len(self.phi)
        half = self._half_columns()
        # A coarse table by robust marching gives every fine ray a close guess, so the fine
        # table costs a short bracketed root find per ray.
        coarse_phi, coarse_theta = self.phi[half[::4]], self.theta[::4]
        cp, ct = np.meshgrid(coarse_phi, coarse_theta, indexing="ij")
        coarse = self._hit(ct.ravel(), cp.ravel(), None).reshape(cp.shape)
        fine_phi, fine_theta = np.meshgrid(self.phi[half], self.theta, indexing="ij")
        guess = _bilinear(coarse, (fine_phi - coarse_phi[0]) / (coarse_phi[1] - coarse_phi[0]),
                          fine_theta / (coarse_theta[1] - coarse_theta[0]))
        r = np.empty((n_phi, len(self.theta)))
        hits = self._hit(fine_theta.ravel(), fine_phi.ravel(), guess.ravel())
        r[half] = hits.reshape(guess.shape)
        mirror = self._mirror_columns()
        r[mirror[half]] = r[half]
        return r

    def _tabulate_hairline(self, points: np.ndarray, hairline, clearance: float) -> np.ndarray:
        """(n_phi,) q of the hairline per phi column: the first theta where the surface drops
        below the hairline height or comes within `clearance` of an ear."""
        angle, height = np.array(hairline, dtype=np.float64).T
        # Mirror the control points to negative angles and past 180 degrees, so the curve is a
        # smooth even, periodic function of the azimuth.
        curve = PchipInterpolator(np.concatenate([-angle[:0:-1], angle, 360 - angle[-2::-1]]),
                                  np.concatenate([height[:0:-1], height, height[-2::-1]]))
        from_face = np.degrees(np.abs(np.angle(np.exp(1j * (self.phi - np.pi / 2)))))
        y = points[:, 1].reshape(self.r.shape)
        ears = self.head.ear_distance(points).reshape(self.r.shape)
        margin = np.minimum(y - curve(from_face)[:, None], ears - clearance)  # > 0 on the scalp
        below = margin < 0
        k = np.where(below.any(axis=1), np.argmax(below, axis=1), len(self.theta) - 1)
        k = np.maximum(k, 1)
        rows = np.arange(len(self.phi))
        m0, m1 = margin[rows, k - 1], margin[rows, k]
        frac = np.where(m0 > m1, np.clip(m0 / np.where(m0 > m1, m0 - m1, 1.0), 0, 1), 1.0)
        q = self.q[rows, k - 1] + frac * (self.q[rows, k] - self.q[rows, k - 1])
        return 0.5 * (q + q[self._mirror_columns()])

    # ------------------------------------------------------------------ rays
    def _directions(self, theta: np.ndarray, phi: np.ndarray) -> np.ndarray:
        s = np.sin(theta)
        return np.column_stack([s * np.cos(phi), np.cos(theta), s * np.sin(phi)])

    def _ray_points(self, theta, phi, r) -> np.ndarray:
        return self.centre + r[:, None] * self._directions(theta, phi)

    def _hit(self, theta: np.ndarray, phi: np.ndarray, guess: np.ndarray | None,
             window: float = 0.004) -> np.ndarray:
        """(M,) radius where each ray meets the surface.

        With a guess, the root is bracketed within `window` of it; rays without a guess, or
        whose bracket shows no crossing, are marched from c outward and take the outermost
        crossing. Either bracket is then closed by the Illinois method.
        """
        dirs = self._directions(theta, phi)
        f = lambda r, idx: self.head.field(self.centre + r[:, None] * dirs[idx])  # noqa: E731
        m = len(theta)
        everyone = np.arange(m)
        if guess is None:
            lo, hi = np.zeros(m), np.zeros(m)
            bad = everyone
        else:
            lo, hi = np.maximum(guess - window, 0.0), guess + window
            f_lo, f_hi = f(lo, everyone), f(hi, everyone)
            bad = np.flatnonzero(~((f_lo < 0) & (f_hi > 0)))
        if len(bad):
            samples = np.linspace(0.0, self._r_max, 48)
            values = f(np.repeat(samples, len(bad)),
                       np.tile(bad, len(samples))).reshape(len(samples), len(bad))
            # The last inside sample brackets the outermost crossing (the one seen from outside).
            last_in = len(samples) - 1 - np.argmax(values[::-1] < 0, axis=0)
            last_in = np.minimum(last_in, len(samples) - 2)
            lo[bad], hi[bad] = samples[last_in], samples[last_in + 1]
        f_lo, f_hi = f(lo, everyone), f(hi, everyone)
        return _illinois(f, lo, hi, f_lo, f_hi)

    def _uv(self, rho: np.ndarray, phi: np.ndarray) -> np.ndarray:
        """(M, 2) uv of polar coordinates rho (metres) and phi."""
        return self.origin + self.scale * rho[:, None] * np.column_stack([np.cos(phi), np.sin(phi)])

    def _polar(self, uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(M,) phi and q = rho^2 of uv."""
        d = (uv - self.origin) / self.scale
        return np.arctan2(d[:, 1], d[:, 0]), d[:, 0] ** 2 + d[:, 1] ** 2

    def _phi_weights(self, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Neighbouring phi columns j0, j1 and the weight t of j1, for (M,) azimuths."""
        n = len(self.phi)
        f = (phi - self.phi[0]) / (2 * np.pi / n)
        j = np.floor(f)
        return j.astype(np.int64) % n, (j.astype(np.int64) + 1) % n, f - j

    def _lookup(self, table: np.ndarray, theta: np.ndarray, phi: np.ndarray) -> np.ndarray:
        """Bilinear value of a (n_phi, n_theta) table at (M,) theta, phi."""
        j0, j1, t = self._phi_weights(phi)
        g = np.clip(theta / self._dtheta, 0.0, len(self.theta) - 1.0)
        i0 = np.minimum(g.astype(np.int64), len(self.theta) - 2)
        tau = g - i0
        return ((1 - t) * ((1 - tau) * table[j0, i0] + tau * table[j0, i0 + 1])
                + t * ((1 - tau) * table[j1, i0] + tau * table[j1, i0 + 1]))


def _bilinear(table: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Bilinear value of a 2-D table at fractional indices a (rows) and b (columns)."""
    a = np.clip(a, 0, table.shape[0] - 1)
    b = np.clip(b, 0, table.shape[1] - 1)
    i = np.minimum(a.astype(np.int64), table.shape[0] - 2)
    j = np.minimum(b.astype(np.int64), table.shape[1] - 2)
    s, t = a - i, b - j
    return ((1 - s) * ((1 - t) * table[i, j] + t * table[i, j + 1])
            + s * ((1 - t) * table[i + 1, j] + t * table[i + 1, j + 1]))


def _illinois(f, lo: np.ndarray, hi: np.ndarray, f_lo: np.ndarray, f_hi: np.ndarray,
              tol: float = 1e-12, max_iter: int = 60) -> np.ndarray:
    """Vectorised Illinois (modified regula falsi) root of f on brackets f(lo) < 0 < f(hi).

    f(r, idx) evaluates the rows idx; only unconverged rows are evaluated each iteration.
    """
    lo, hi, f_lo, f_hi = lo.copy(), hi.copy(), f_lo.copy(), f_hi.copy()
    x = 0.5 * (lo + hi)
    last_side = np.zeros(len(lo), np.int8)  # +1: lo moved last, -1: hi moved last, 0: neither
    active = np.arange(len(lo))
    for _ in range(max_iter):
        if not len(active):
            break
        a, b, fa, fb = lo[active], hi[active], f_lo[active], f_hi[active]
        c = np.where(fb != fa, b - fb * (b - a) / np.where(fb != fa, fb - fa, 1.0), 0.5 * (a + b))
        fc = f(c, active)
        x[active] = c
        neg = fc < 0
        side = np.where(neg, 1, -1).astype(np.int8)
        # An endpoint that stays put twice in a row gets its value halved: this keeps regula
        # falsi from creeping toward the root from one side only.
        again = side == last_side[active]
        lo[active], hi[active] = np.where(neg, c, a), np.where(neg, b, c)
        f_lo[active] = np.where(neg, fc, np.where(again, 0.5 * fa, fa))
        f_hi[active] = np.where(neg, np.where(again, 0.5 * fb, fb), fc)
        last_side[active] = side
        done = (np.abs(fc) < tol) | (hi[active] - lo[active] < tol)
        active = active[~done]
    return x


@functools.lru_cache(maxsize=1)
def canonical_scalp() -> ScalpMap:
    """The ScalpMap of CANONICAL_HEAD, built once per process."""
    return ScalpMap(CANONICAL_HEAD)
