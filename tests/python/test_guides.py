from itertools import combinations

import numpy as np
import pytest

from tress.core.guides import METHODS, select_guides
from tress.core.metrics import chamfer, pairwise_distance
from tress.core.spectral import decompose
from tress.tools.parametric_hair import sample_hairstyle


def _features(n, seed):
    hair = sample_hairstyle(n, seed=seed, curl_radius=0.004)
    roots = hair.roots
    uv = (roots[:, [0, 2]] - roots[:, [0, 2]].min(0)) / np.ptp(roots[:, [0, 2]], axis=0)
    return decompose(hair.dense(), root_uv=uv).world_low(), uv


@pytest.mark.parametrize("seed", range(5))
def test_theorem_1_kmedoids_is_the_exhaustive_chamfer_optimum(seed):
    features, _ = _features(12, seed)
    subsets = [list(s) for s in combinations(range(12), 3)]
    cd = [chamfer(features, features[s]) for s in subsets]
    dist = pairwise_distance(features, features)
    medoid_cost = [dist[:, s].min(axis=1).sum() for s in subsets]
    # the theorem: the k-medoids objective and the chamfer distance have the same minimiser
    assert cd[int(np.argmin(medoid_cost))] == pytest.approx(min(cd), rel=1e-9)
    # and FasterPAM (with restarts past its local optima) finds it
    guides = select_guides(features, 3, "kmedoids", seed=seed, restarts=8)
    assert chamfer(features, features[guides.index]) == pytest.approx(min(cd), rel=1e-9)


def test_kmedoids_beats_random_subsets_and_every_baseline():
    features, uv = _features(2000, 7)
    guides = select_guides(features, 64, "kmedoids")
    rng = np.random.default_rng(0)
    random_best = min(chamfer(features, features[rng.choice(2000, 64, replace=False)]) for _ in range(200))
    assert guides.loss < random_best
    assert guides.loss == pytest.approx(chamfer(features, features[guides.index]), rel=1e-9)
    for method in METHODS[1:]:
        assert guides.loss < select_guides(features, 64, method, root_uv=uv).loss, method


def test_every_method_returns_k_distinct_strands_deterministically():
    features, uv = _features(600, 3)
    for method in METHODS:
        a = select_guides(features, 50, method, seed=4, root_uv=uv)
        b = select_guides(features, 50, method, seed=4, root_uv=uv)
        assert len(np.unique(a.index)) == 50, method
        np.testing.assert_array_equal(a.index, b.index)


def test_sampled_kmedoids_stays_close_to_the_exact_run():
    features, _ = _features(3000, 5)
    exact = select_guides(features, 32, "kmedoids")
    sampled = select_guides(features, 32, "kmedoids", max_exact=1000)
    assert exact.exact and not sampled.exact
    assert sampled.loss < 1.05 * exact.loss


@pytest.mark.parametrize(
    "k, method, message",
    [(0, "kmedoids", "1 <= k <= N"), (11, "kmedoids", "1 <= k <= N"), (3, "pam", "Unknown guide method"),
     (3, "grid", "root_uv")],
)
def test_bad_requests_are_named(k, method, message):
    features, _ = _features(10, 0)
    with pytest.raises(ValueError, match=message):
        select_guides(features, k, method)
