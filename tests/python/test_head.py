"""The canonical head (signed distance, mesh) and the area-preserving scalp map."""

import numpy as np
import pytest
from scipy.spatial import cKDTree
from skimage.measure import marching_cubes

from tress.head.scalp import EAR_CLEARANCE, ScalpMap, canonical_scalp
from tress.head.sdf import CANONICAL_HEAD, Head, HeadMesh

# USC-HairSalon head extents (metres), min and max per axis.
EXTENTS = np.array([[-0.116, 1.548, -0.120], [0.114, 1.887, 0.137]])


@pytest.fixture(scope="module")
def mesh() -> HeadMesh:
    return CANONICAL_HEAD.mesh(128)


@pytest.fixture(scope="module")
def scalp() -> ScalpMap:
    return canonical_scalp()


def _scalp_uv(scalp: ScalpMap, n: int, seed: int) -> np.ndarray:
    """(<= n, 2) random uv inside the hairline."""
    uv = np.random.default_rng(seed).uniform(0.0, 1.0, (4 * n, 2))
    return uv[scalp.is_scalp(uv)][:n]


def _point_triangle_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray,
                             c: np.ndarray) -> np.ndarray:
    """(T,) distance from point p (3,) to triangles (T, 3) a, b, c: the closest point on each
    triangle is the projection onto its plane when that falls inside, else on an edge."""
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    proj = p - ((p - a) * n).sum(axis=1, keepdims=True) * n
    inside = np.ones(len(a), bool)
    for u, v in ((a, b), (b, c), (c, a)):
        inside &= (np.cross(v - u, proj - u) * n).sum(axis=1) >= 0
    best = np.where(inside, np.linalg.norm(p - proj, axis=1), np.inf)
    for u, v in ((a, b), (b, c), (c, a)):
        e = v - u
        t = np.clip(((p - u) * e).sum(axis=1) / np.maximum((e * e).sum(axis=1), 1e-300), 0, 1)
        best = np.minimum(best, np.linalg.norm(p - (u + t[:, None] * e), axis=1))
    return best


def test_point_triangle_distance_helper():
    a, b, c = (np.array([[0.0, 0, 0]]), np.array([[1.0, 0, 0]]), np.array([[0.0, 1, 0]]))
    assert _point_triangle_distance(np.array([0.2, 0.2, 0.5]), a, b, c)[0] == pytest.approx(0.5)
    assert _point_triangle_distance(np.array([2.0, 0, 0]), a, b, c)[0] == pytest.approx(1.0)
    corner = _point_triangle_distance(np.array([1.0, 1, 0]), a, b, c)[0]
    assert corner == pytest.approx(np.sqrt(0.5))


# ------------------------------------------------------------------------------ head
def test_mesh_bounding_box_matches_extents(mesh):
    lo, hi = mesh.vertices.min(axis=0), mesh.vertices.max(axis=0)
    np.testing.assert_allclose(lo, EXTENTS[0], atol=0.005)
    np.testing.assert_allclose(hi, EXTENTS[1], atol=0.005)


def test_mesh_arrays_and_orientation(mesh):
    assert mesh.vertices.dtype == np.float32 and mesh.faces.dtype == np.int32
    assert mesh.normals.shape == mesh.vertices.shape
    v = mesh.vertices.astype(np.float64)[mesh.faces]
    face_normal = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    # Counter-clockwise from outside: face normals agree with the field's outward normals.
    agree = (face_normal * mesh.normals[mesh.faces].mean(axis=1)).sum(axis=1) > 0
    assert agree.mean() > 0.999
    assert np.abs(CANONICAL_HEAD.sdf(mesh.vertices[::50])).max() < 2e-4


def test_write_obj(mesh, tmp_path):
    path = tmp_path / "head.obj"
    mesh.write_obj(path)
    lines = path.read_text().splitlines()
    assert sum(line.startswith("v ") for line in lines) == len(mesh.vertices)
    assert sum(line.startswith("vn ") for line in lines) == len(mesh.vertices)
    faces = [line for line in lines if line.startswith("f ")]
    assert len(faces) == len(mesh.faces)
    assert faces[0] == "f {0}//{0} {1}//{1} {2}//{2}".format(*(mesh.faces[0] + 1))
    assert list(tmp_path.iterdir()) == [path]  # no temp file left behind


def test_sdf_sign():
    head = CANONICAL_HEAD
    inside = np.array([head.crown_centre, [head.x_c, 1.62, -0.02], [head.x_c, 1.70, 0.05],
                       [head.x_c, 1.880, -0.006]])
    outside = np.array([[head.x_c, 1.895, -0.006], [0.3, 1.7, 0.0], [head.x_c, 1.70, 0.2],
                        [head.x_c, 1.54, -0.02], *EXTENTS])
    assert np.all(head.sdf(inside) < 0)
    assert np.all(head.sdf(outside) > 0)
    assert head.sdf(outside[:1])[0] == pytest.approx(0.008, abs=2e-4)  # 8 mm above the crown


def test_sdf_accurate_near_surface():
    """|sdf| against brute-force distance to a 0.4 mm marching-cubes mesh of local patches,
    for points within 2 mm of the surface at sites that include every blend and feature."""
    head = CANONICAL_HEAD
    rng = np.random.default_rng(0)
    x = head.x_c
    sites = [(x, 1.9, 0.0), (x, 1.80, 0.2), (x, 1.70, 0.2), (x + 0.034, 1.72, 0.2),
             (0.2, 1.715, -0.01), (0.089, 1.733, 0.0), (0.097, 1.749, -0.011),
             (-0.084, 1.717, -0.027),
             (x, 1.62, 0.06), (x, 1.68, -0.2), (0.1, 1.60, -0.02), (0.1, 1.70, 0.08),
             (x + 0.006, 1.74, 0.2), (0.2, 1.80, 0.0)]
    errors = []
    for site in head.project(np.array(sites)):
        half, step = 0.008, 0.0004
        count = int(round(2 * half / step)) + 1
        axes = [site[i] - half + step * np.arange(count) for i in range(3)]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
        volume = head.field(grid.reshape(-1, 3)).reshape(grid.shape[:3])
        verts, faces, _, _ = marching_cubes(volume, 0.0, spacing=(step,) * 3,
                                            allow_degenerate=False)
        tri = (verts + grid[0, 0, 0])[faces]
        base = head.project(site + rng.uniform(-0.003, 0.003, (40, 3)))
        base = base[np.abs(base - site).max(axis=1) < half - 0.0025]  # away from the patch edge
        offset = rng.uniform(-0.002, 0.002, len(base))
        query = base + offset[:, None] * head.normal(base)
        truth = np.array([_point_triangle_distance(q, tri[:, 0], tri[:, 1], tri[:, 2]).min()
                          for q in query])
        sdf = head.sdf(query)
        assert np.all(np.sign(sdf) == np.sign(offset))
        errors.append(np.abs(np.abs(sdf) - truth))
    errors = np.concatenate(errors)
    assert len(errors) > 300
    assert errors.max() < 1e-4  # measured 0.06 mm (docs/head.md)


def test_project_and_normal(mesh):
    head = CANONICAL_HEAD
    rng = np.random.default_rng(1)
    d = rng.normal(size=(2000, 3))
    far = head.project(head.crown_centre + 0.3 * d)  # up to a metre away: still lands
    assert np.abs(head.field(far)).max() < 1e-11
    n = head.normal(far)
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-12)
    # Within 2 mm the foot of the gradient line is the closest point: no mesh vertex is nearer
    # (away from the sharp rim of the neck's flat cut, where inside points have two feet).
    keep = far[:, 1] > 1.556
    far, n = far[keep], n[keep]
    near = far + rng.uniform(-0.002, 0.002, (len(far), 1)) * n
    on = head.project(near)
    assert np.abs(head.field(on)).max() < 1e-11
    step = np.linalg.norm(near - on, axis=1)
    vertex = cKDTree(mesh.vertices).query(near)[0]
    assert np.all(step <= vertex + 1e-4)
    np.testing.assert_allclose(step, np.abs(head.sdf(near)), atol=1e-6)


def test_mirror_symmetry():
    head = CANONICAL_HEAD
    p = np.random.default_rng(2).uniform(*head.bounds, size=(2000, 3))
    m = head.mirror_x(p)
    np.testing.assert_allclose(m[:, 0] - head.x_c, head.x_c - p[:, 0], atol=1e-15)
    np.testing.assert_allclose(head.mirror_x(m), p, atol=1e-15)
    np.testing.assert_allclose(head.sdf(m), head.sdf(p), atol=1e-12)


def test_bad_shapes_raise():
    with pytest.raises(ValueError, match=r"Expected points of shape \(M, 3\)"):
        CANONICAL_HEAD.sdf(np.zeros((4, 2)))
    with pytest.raises(ValueError, match=r"Expected points of shape \(M, 3\)"):
        canonical_scalp().to_uv(np.zeros(3))
    with pytest.raises(ValueError, match=r"Expected uv of shape \(M, 2\)"):
        canonical_scalp().from_uv(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="multiple of 4"):
        ScalpMap(Head(), n_phi=30)


# ------------------------------------------------------------------------------ scalp map
def test_canonical_scalp_is_cached():
    assert canonical_scalp() is canonical_scalp()


def test_uv_point_uv_round_trip(scalp):
    uv = _scalp_uv(scalp, 5000, seed=3)
    surface = scalp.from_uv(uv)
    assert np.abs(CANONICAL_HEAD.sdf(surface.points)).max() < 1e-6
    np.testing.assert_allclose(np.linalg.norm(surface.normals, axis=1), 1.0, atol=1e-12)
    assert np.abs(scalp.to_uv(surface.points) - uv).max() < 1e-6


def test_point_uv_point_round_trip(scalp):
    head = CANONICAL_HEAD
    from_uv_points = scalp.from_uv(_scalp_uv(scalp, 3000, seed=4)).points
    # Surface points not made by the map: closest points of random points around the crown.
    rng = np.random.default_rng(5)
    d = rng.normal(size=(6000, 3))
    d[:, 1] = np.abs(d[:, 1])
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    projected = head.project(head.crown_centre + 0.25 * d)
    projected = projected[scalp.is_scalp(scalp.to_uv(projected))]
    assert len(projected) > 1000
    for points in (from_uv_points, projected):
        back = scalp.from_uv(scalp.to_uv(points)).points
        assert np.linalg.norm(back - points, axis=1).max() < 1e-4


def test_scalp_fills_the_unit_square(scalp):
    from tress.head.scalp import UV_MARGIN

    axis = (np.arange(400) + 0.5) / 400
    uv = np.stack(np.meshgrid(axis, axis, indexing="ij"), axis=-1).reshape(-1, 2)
    inside = uv[scalp.is_scalp(uv)]
    lo, hi = inside.min(axis=0), inside.max(axis=0)
    # the scalp's bounding box is the square less the margin: the wider side touches it
    assert lo.min() >= UV_MARGIN - 2e-3 and hi.max() <= 1 - UV_MARGIN + 2e-3
    assert min(lo.min(), 1 - hi.max()) < UV_MARGIN + 2e-3
    assert len(inside) / len(uv) > 0.65  # most uv cells hold scalp
    line = scalp.hairline_uv()
    assert line.min() >= UV_MARGIN - 1e-9 and line.max() <= 1 - UV_MARGIN + 1e-9

def test_equal_area(scalp):
    d = scalp.area_distortion(64)
    assert d.n_cells > 1000
    assert np.abs(d.ratio[np.isfinite(d.ratio)] - 1).max() < 4e-3  # measured 2.6e-3 (crown cell)
    assert d.std < 5e-4  # measured 1.1e-4


def test_plain_lambert_distorts_more(scalp):
    ours, lambert = scalp.area_distortion(64), scalp.area_distortion(64, lambert=True)
    assert lambert.n_cells > 1000
    assert lambert.std > 0.1 and lambert.std > 100 * ours.std  # measured 0.127 vs 7e-5
    assert lambert.min < 0.8 and lambert.max > 1.15


def test_mirror_maps_u_to_one_minus_u(scalp):
    head = CANONICAL_HEAD
    points = scalp.from_uv(_scalp_uv(scalp, 3000, seed=7)).points
    uv = scalp.to_uv(points)
    mirrored = scalp.to_uv(head.mirror_x(points))
    np.testing.assert_allclose(mirrored, np.column_stack([1 - uv[:, 0], uv[:, 1]]), atol=1e-9)
    grid = np.random.default_rng(8).uniform(0, 1, (5000, 2))
    flipped = np.column_stack([1 - grid[:, 0], grid[:, 1]])
    assert np.array_equal(scalp.is_scalp(grid), scalp.is_scalp(flipped))


def test_uv_orientation(scalp):
    c = scalp.head.crown_centre
    u0, v0 = scalp.origin  # the crown
    u_plus, v_plus = scalp.to_uv(np.array([c + [0.2, -0.05, 0.0], c + [0.0, -0.05, 0.2]]))
    assert u_plus[0] > u0 and abs(u_plus[1] - v0) < 1e-9  # +x -> larger u
    assert v_plus[1] > v0 and abs(v_plus[0] - u0) < 1e-9  # face (+z) -> larger v
    assert u0 == 0.5  # the symmetry plane
    np.testing.assert_allclose(scalp.to_uv(np.array([c + [0, 0.1, 0]])), [[u0, v0]])


def test_scalp_region(scalp):
    head = CANONICAL_HEAD
    axis = np.linspace(0, 1, 200)
    uv = np.stack(np.meshgrid(axis, axis, indexing="ij"), axis=-1).reshape(-1, 2)
    points = scalp.from_uv(uv[scalp.is_scalp(uv)]).points
    # Roots can lie anywhere USC-HairSalon's do: y 1.689..1.887.
    assert points[:, 1].min() == pytest.approx(1.690, abs=0.003)
    assert points[:, 1].max() == pytest.approx(1.887, abs=0.001)
    # the mask interpolates the hairline between table columns: ~1 mm of slack at the ears
    assert head.ear_distance(points).min() > EAR_CLEARANCE - 0.002
    # The hairline crosses the forehead's centre line at about y 1.80.
    front = points[(np.abs(points[:, 0] - head.x_c) < 0.004) & (points[:, 2] > 0)]
    assert front[:, 1].min() == pytest.approx(1.800, abs=0.003)
    # The face is bare.
    face = head.project(np.array([[head.x_c, 1.70, 0.2], [head.x_c + 0.034, 1.72, 0.2],
                                  [head.x_c, 1.63, 0.2], [head.x_c, 1.76, 0.2]]))
    assert not scalp.is_scalp(scalp.to_uv(face)).any()
    # The hairline polyline closes and bounds the mask.
    line = scalp.hairline_uv()
    np.testing.assert_allclose(line[0], line[-1])
    inner = scalp.origin + 0.99 * (line - scalp.origin)
    outer = scalp.origin + 1.01 * (line - scalp.origin)
    assert scalp.is_scalp(inner).all() and not scalp.is_scalp(outer).any()


def test_root_weights_draw_no_root_outside_the_hairline():
    import torch

    from tress.head.scalp import canonical_scalp
    from tress.runtime.torch_generate import density_roots_torch, root_weights

    scalp = canonical_scalp()
    coverage = scalp.coverage(32)
    assert 0.65 < coverage.mean() < 0.75  # the scalp fills 71 % of the uv square
    assert (coverage == 0).any() and (coverage == 1).any()
    weights = root_weights(torch.zeros(1, 2, 32, 32))  # uniform logits
    np.testing.assert_allclose(weights[0, 0].numpy() * 1024, coverage, rtol=1e-5)
    uv = density_roots_torch(weights[:, 1], 4000, generator=torch.Generator().manual_seed(0))[0].double().numpy()
    # Off the scalp only in the part of a boundary cell outside the hairline: a few percent.
    assert (~scalp.is_scalp(uv)).mean() < 0.05
