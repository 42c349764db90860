"""tress.synth: the procedural groomer.

Most checks run on one 1,500-strand hairstyle per style (seed 0), groomed once for the module.
"""
import json

import numpy as np
import pytest
from scipy.spatial import cKDTree

from tress.head.scalp import canonical_scalp
from tress.head.sdf import CANONICAL_HEAD
from tress.synth import STYLES, curl_energy, groom
from tress.synth.measure import segment_deviation
from tress.synth.ponytail import tie_point
from tress.synth.roots import jittered_uv

N = 1500
STRAIGHT = ("medium_straight", "long_straight")


@pytest.fixture(scope="module")
def groomed():
    return {style: groom(style, 0, n_strands=N) for style in STYLES}


def test_catalogue_has_the_issue_styles():
    assert set(STYLES) == {"buzz", "short", "medium_straight", "long_straight", "bob",
                           "side_part", "bangs", "ponytail", "wavy", "curly", "coily"}


def test_describe_is_json_with_valid_ranges():
    for name, spec in STYLES.items():
        d = json.loads(json.dumps(spec.describe()))
        assert d["description"]

        def ranges(block):
            for value in block.values():
                if isinstance(value, dict):
                    yield from ranges(value)
                elif isinstance(value, list):
                    yield value

        for lo, hi in ranges(d):
            assert lo <= hi, name


def test_same_seed_same_hair_other_seed_other_hair():
    a, b = groom("wavy", 7, n_strands=400), groom("wavy", 7, n_strands=400)
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.root_uv, b.root_uv)
    c = groom("wavy", 8, n_strands=400)
    assert np.abs(c.points - a.points).max() > 0.01
    d = groom("curly", 7, n_strands=400)  # styles draw their own streams
    assert np.abs(d.points - a.points).max() > 0.01


@pytest.mark.parametrize("style", sorted(STYLES))
def test_counts_points_and_extras(groomed, style):
    hair = groomed[style]
    assert hair.n_strands == N
    assert np.all(hair.counts == 100)
    assert hair.root_uv.shape == (N, 2) and hair.guide is None
    assert np.isfinite(hair.points).all()


def test_point_count_is_honoured():
    hair = groom("curly", 1, n_strands=50, n_points=64)
    assert hair.n_strands == 50 and np.all(hair.counts == 64)


@pytest.mark.parametrize("style", sorted(STYLES))
def test_roots_on_the_scalp_inside_the_hairline(groomed, style):
    hair = groomed[style]
    scalp = canonical_scalp()
    roots = hair.roots.astype(np.float64)
    assert np.abs(CANONICAL_HEAD.sdf(roots)).max() <= 0.5e-3
    assert scalp.is_scalp(hair.root_uv.astype(np.float64)).all()
    np.testing.assert_allclose(scalp.to_uv(roots), hair.root_uv, atol=1e-4)


@pytest.mark.parametrize("style", sorted(STYLES))
def test_no_penetration_and_equal_segments(groomed, style):
    """At most 0.1 % of all points deeper than 1 mm inside the head (exact Head.sdf), and every
    segment within 1 % of its own strand's mean segment length."""
    hair = groomed[style]
    depth = -CANONICAL_HEAD.sdf(hair.points.astype(np.float64))
    assert np.mean(depth > 1e-3) <= 1e-3
    assert segment_deviation(hair).max() <= 0.01


@pytest.mark.parametrize("style", sorted(set(STYLES) - {"coily"}))
def test_strands_do_not_fold(groomed, style):
    """Under 10 % of strands turn back on themselves anywhere (over 90 degrees between two
    segments; short hair has 7 %). Coily hair turns that far by design; a ponytail's strands,
    blended index by index toward the tie, once folded in most of its strands."""
    x = groomed[style].dense().astype(np.float64)
    step = np.diff(x, axis=1)
    step /= np.linalg.norm(step, axis=-1, keepdims=True)
    folded = ((step[:, 1:] * step[:, :-1]).sum(-1) < 0).any(axis=1)
    assert folded.mean() < 0.1


def test_roots_are_stratified():
    """Jittered sampling: far fewer near-coincident roots than uniform sampling gives."""
    rng = np.random.default_rng(0)
    n = 4000
    uv = jittered_uv(n, rng)
    scalp = canonical_scalp()
    uniform = rng.uniform(0, 1, (3 * n, 2))
    uniform = uniform[scalp.is_scalp(uniform)][:n]
    spacing = np.sqrt(0.71 / n)  # mean root spacing in uv: the scalp is 71 % of the square

    def close(p):  # share of roots with a neighbour under 0.3 spacings away
        return np.mean(cKDTree(p).query(p, 2)[0][:, 1] < 0.3 * spacing)

    assert len(uv) == n and scalp.is_scalp(uv).all()
    assert close(uv) < 0.5 * close(uniform)


def test_lengths_order_and_ranges(groomed):
    mean = {s: np.mean([groomed[s].lengths().mean()] +
                       [groom(s, seed, n_strands=300).lengths().mean() for seed in (1, 2)])
            for s in ("buzz", "short", "medium_straight", "long_straight")}
    assert mean["buzz"] < mean["short"] < mean["medium_straight"] < mean["long_straight"]
    assert 0.005 <= mean["buzz"] <= 0.02
    assert 0.03 <= mean["short"] <= 0.10
    assert 0.15 <= mean["medium_straight"] <= 0.30
    assert 0.35 <= mean["long_straight"] <= 0.60


def test_curl_band_rises_straight_wavy_curly_coily(groomed):
    """Share of the derivative's DCT energy in coefficients 8..40 (the representation's curl
    band), averaged over strands and three seeds."""
    def band(style):
        return np.mean([curl_energy(groomed[style]).mean()] +
                       [curl_energy(groom(style, seed, n_strands=300)).mean() for seed in (1, 2)])

    straight = max(band(s) for s in STRAIGHT)
    wavy, curly, coily = band("wavy"), band("curly"), band("coily")
    assert straight < wavy < curly < coily
    assert straight < 0.01 and coily > 0.6


def test_curl_energy_of_known_shapes():
    t = np.linspace(0, 1, 100)[None, :, None]
    line = np.concatenate([0 * t, -0.3 * t, 0 * t], axis=2)
    angle = 2 * np.pi * 10 * t[..., 0]
    helix = np.stack([0.01 * np.cos(angle), -0.1 * t[..., 0], 0.01 * np.sin(angle)], axis=2)
    assert curl_energy(line)[0] < 1e-12
    assert curl_energy(helix)[0] > 0.9


def test_bob_ends_in_a_clean_line_at_the_jaw(groomed):
    hair = groomed["bob"]
    tips = hair.dense()[:, -1]
    # Strands long enough to reach the cut end on it: a clean line near the jaw (y 1.63-1.67).
    cut = tips[tips[:, 1] < 1.70]
    assert len(cut) > 0.5 * N
    slope = STYLES["bob"].cut.slope[1]
    assert np.all(cut[:, 1] > 1.63 - slope * 0.15 - 0.01) and np.all(cut[:, 1] < 1.70)


def test_bangs_cover_the_forehead_to_the_brows(groomed):
    x = groomed["bangs"].dense()
    tips = x[:, -1]
    front = (np.abs(tips[:, 0] - CANONICAL_HEAD.x_c) < 0.04) & (tips[:, 2] > 0.07)
    assert front.sum() > 0.03 * N  # a fringe hangs in front of the forehead
    assert np.all((tips[front, 1] > 1.72) & (tips[front, 1] < 1.79))  # ... ending at the brows


def test_ponytail_strands_pass_through_the_tie(groomed):
    x = groomed["ponytail"].dense()
    spec = STYLES["ponytail"].tie
    ties = [tie_point(y, np.mean(spec.lift)) for y in np.linspace(*spec.y, 9)]
    near = [np.linalg.norm(x - tie, axis=2).min(axis=1) < 0.03 for tie in ties]
    assert max(np.mean(n) for n in near) > 0.9


def test_face_stays_clear(groomed):
    """No hair but a fringe hangs in front of the eyes and nose."""
    for style, hair in groomed.items():
        if style == "bangs":
            continue
        p = hair.points
        eyes = (np.abs(p[:, 0] - CANONICAL_HEAD.x_c) < 0.05) & (p[:, 1] > 1.68) & (
            p[:, 1] < 1.76) & (p[:, 2] > 0.08)
        assert eyes.mean() < 1e-3, style


@pytest.mark.parametrize("bad", [0, -5, 1_000_001, 2.5, True])
def test_bad_strand_counts(bad):
    with pytest.raises(ValueError, match="n_strands"):
        groom("bob", 0, n_strands=bad)


def test_unknown_style_lists_the_styles():
    with pytest.raises(ValueError) as error:
        groom("mohawk", 0)
    for name in STYLES:
        assert name in str(error.value)


def test_same_hair_in_a_fresh_process():
    """No dependence on hash seeds, import order or process state."""
    import hashlib
    import os
    import subprocess
    import sys

    code = ("import hashlib; from tress.synth import groom; "
            "print(hashlib.sha256(groom('side_part', 5, n_strands=200).points.tobytes()).hexdigest())")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "PYTHONHASHSEED": "123"})
    here = hashlib.sha256(groom("side_part", 5, n_strands=200).points.tobytes()).hexdigest()
    assert out.stdout.strip() == here
