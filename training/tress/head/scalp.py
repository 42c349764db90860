"""The canonical head's area-preserving scalp UV map.

`ScalpMap` maps the scalp of a `Head` (tress.head.sdf) to uv in [0, 1]^2 with exactly preserved
area (a Lambert azimuthal equal-area map about the crown, corrected for the head's shape), and
back. docs/head.md gives the formulas and measured errors.

Shape letters: M query points.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator

from tress.head.sdf import CANONICAL_HEAD, Head, check_points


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
