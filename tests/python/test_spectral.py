import numpy as np
import pytest

from tress.core import spectral
from tress.core.spectral import SpectralConfig, compose, compose_spectrum, decompose, lowpass, lowpass_error


def _uv(strands):
    return np.zeros((len(strands), 2))


def test_shapes_follow_the_cut_offs(curly):
    s = decompose(curly, root_uv=_uv(curly))
    assert s.low.shape == (400, 16, 3) and s.high.shape == (400, 32, 3)
    np.testing.assert_array_equal(s.low[:, 0], 0.0)
    cfg = SpectralConfig(low_cut=6, high_cut=20)
    s = decompose(curly, cfg, root_uv=_uv(curly))
    assert s.low.shape == (400, 12, 3) and s.high.shape == (400, 14, 3)
    assert compose_spectrum(s).shape == (400, 100, 3)


@pytest.mark.parametrize("fixture", ["straight", "curly"])
def test_compose_inverts_decompose_when_every_coefficient_is_kept(fixture, request):
    strands = request.getfixturevalue(fixture)
    cfg = SpectralConfig(high_cut=99)
    rebuilt = compose_spectrum(decompose(strands, cfg, root_uv=_uv(strands)))
    assert np.linalg.norm(rebuilt - strands, axis=2).max() < 1e-5


def test_low_pass_hair_is_exactly_the_dct_derivative_filter(curly):
    s = decompose(curly, root_uv=_uv(curly))
    low_hair = compose(s.root, s.low, s.high, curliness=0.0)
    np.testing.assert_allclose(low_hair, lowpass(curly, 8, "dct", "derivative"), atol=2e-7)
    # and the 40-band hair is the 40-coefficient filter: nothing is lost between the two bands
    np.testing.assert_allclose(compose_spectrum(s), lowpass(curly, 40), atol=2e-7)


def test_curliness_scales_the_high_band_and_never_moves_roots(curly):
    s = decompose(curly, root_uv=_uv(curly))
    c0, c1, c2 = (compose(s.root, s.low, s.high, c) for c in (0.0, 1.0, 2.0))
    np.testing.assert_allclose(c2 - c1, c1 - c0, atol=1e-6)
    for c in (c0, c1, c2):
        np.testing.assert_array_equal(c[:, 0], s.root)
    assert np.abs(c1 - c0).max() > 5e-3  # the 8 mm curls are in the high band


def test_fast_operators_equal_the_reference_recipe(curly):
    s = decompose(curly, root_uv=_uv(curly))
    low, high = spectral.decompose_recipe(curly.astype(np.float64))
    np.testing.assert_allclose(s.low, low, atol=1e-7)
    np.testing.assert_allclose(s.high, high, atol=1e-7)
    rebuilt = spectral.compose_recipe(s.low.astype(np.float64), s.high.astype(np.float64)) + s.root[:, None]
    np.testing.assert_allclose(compose_spectrum(s), rebuilt, atol=1e-6)


def test_the_stored_low_curve_stays_on_the_low_pass_curve(curly):
    # the exact-band correction moves the spline samples by micrometres, not more
    s = decompose(curly, root_uv=_uv(curly))
    plain = spectral.resample_uniform(lowpass(curly, 8) - curly[:, :1], 16)
    assert np.abs(plain - s.low).max() < 1e-4


def test_dct_on_derivatives_beats_the_other_filters_on_curly_strands(curly):
    err = {(t, d): lowpass_error(curly, 8, t, d) for t in ("dct", "dft") for d in ("position", "derivative")}
    assert err["dct", "derivative"] < err["dft", "position"]
    assert err["dct", "derivative"] < err["dft", "derivative"]
    assert err["dct", "position"] < err["dft", "position"]


def test_derivative_filters_keep_the_root(curly):
    for t in ("dct", "dft"):
        np.testing.assert_allclose(lowpass(curly, 8, t, "derivative")[:, 0], curly[:, 0], atol=1e-7)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: decompose(np.zeros((4, 50, 3)), root_uv=np.zeros((4, 2))), r"\(N, 100, 3\)"),
        (lambda: decompose(np.full((1, 100, 3), np.nan), root_uv=np.zeros((1, 2))), "non-finite"),
        (lambda: decompose(np.zeros((2, 100, 3)), root_uv=np.zeros((3, 2))), "root_uv"),
        (lambda: compose(np.zeros((2, 3)), np.zeros((2, 15, 3))), r"low \(N, 16, 3\)"),
        (lambda: compose(np.zeros((2, 3)), np.zeros((2, 16, 3)), np.zeros((2, 31, 3))), "high"),
        (lambda: compose(np.zeros((2, 3)), np.zeros((2, 16, 3)), None, np.inf), "curliness"),
        (lambda: SpectralConfig(low_cut=10, high_cut=8), "low_cut <= high_cut"),
        (lambda: lowpass(np.zeros((2, 100, 3)), 8, "fft"), "transform"),
    ],
)
def test_bad_input_is_named(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_fig6_ordering_on_real_curly_hair():
    """The CT2Hair curly fixture: DCT beats DFT in both domains, derivatives beat positions."""
    from conftest import FIXTURES
    from tress import formats

    strands = formats.read(FIXTURES / "hairutil" / "Curly_100.ply").resample(100).dense()
    for cut in (6, 8, 12):
        err = {(t, d): lowpass_error(strands, cut, t, d) for t in ("dct", "dft") for d in ("position", "derivative")}
        assert err["dct", "derivative"] < err["dct", "position"] < err["dft", "position"], cut
        assert err["dct", "derivative"] < err["dft", "derivative"] < err["dft", "position"], cut
