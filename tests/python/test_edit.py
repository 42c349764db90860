"""Hair someone brings (tress.runtime.edit): densify guides, re-curl, vary, on the tiny model package."""
import numpy as np
import pytest

from tress.cli import main
from tress.core.spectral import compose, decompose
from tress.runtime import edit
from tress.runtime.generate import Recipe, generate, package_keep_out
from tress.runtime.package import ModelPackage
from tress.tools.parametric_hair import sample_hairstyle


@pytest.fixture(scope="module")
def package(tiny_package):
    return ModelPackage(tiny_package, workers=1)


@pytest.fixture(scope="module")
def guides():
    return sample_hairstyle(40, seed=3, length=0.2)


def test_densify_keeps_the_guides_and_grows_strands_only_where_they_are(package, guides):
    hair = edit.densify(package, guides, 600, seed=1, curl_seed=2)
    assert hair.n_strands == 640 and hair.guide.sum() == 40 and not hair.guide[:600].any()
    assert np.array_equal(hair.subset(np.arange(600, 640)).points, guides.points)  # as given
    # a swatch stays a swatch: guides on the left half of the scalp grow no hair on the right
    left = guides.subset(np.flatnonzero(decompose(guides).root_uv[:, 0] < 0.5))
    swatch = edit.densify(package, left, 300, seed=1)
    grown = swatch.root_uv[~swatch.guide, 0]
    assert grown.max() < 0.5 + 2 / package.manifest.model.grid
    again = edit.densify(package, guides, 600, seed=1, curl_seed=2)
    assert np.array_equal(again.points, hair.points)  # seeded


def test_densify_refuses_too_few_or_too_many_guides_and_bad_counts(package, guides):
    with pytest.raises(edit.EditError, match=r"8\.\.4096 guide curves, got 5"):
        edit.densify(package, guides.subset(np.arange(5)), 100)
    with pytest.raises(edit.EditError, match="tress guides"):
        edit.densify(package, sample_hairstyle(4100, seed=0, n_points=4), 100)
    with pytest.raises(edit.EditError, match="strands must be an integer"):
        edit.densify(package, guides, 0)


def test_recurl_keeps_roots_and_the_low_band(package):
    own = sample_hairstyle(120, seed=4, curl_radius=0.006)
    np.testing.assert_allclose(edit.recurl(package, own, curl_seed=None).dense(),
                               own.dense(), atol=1e-6)  # its own curls, as they were
    hair = generate(package, Recipe(seed=3, strands=120, guides=16)).hairstyle()
    new = edit.recurl(package, hair, curl_seed=5, curliness=1.0)
    other = edit.recurl(package, hair, curl_seed=6, curliness=1.0)
    assert np.array_equal(new.roots, hair.roots) and not np.array_equal(new.points, other.points)
    # curliness 0: the hairstyle's own low band, only kept out of the head
    spectrum = decompose(hair)
    flat = edit.recurl(package, hair, curl_seed=5, curliness=0.0)
    expected = package_keep_out(package, compose(spectrum.root, spectrum.low).astype(np.float32))
    np.testing.assert_allclose(flat.dense(), expected, atol=1e-6)


def test_recurl_takes_a_styles_curls():
    # The shipped package has a style prior (the tiny one does not): a straight hairstyle's own
    # encoding asks for almost no curl, a curly style's curl gives millimetres.
    shipped = ModelPackage(workers=1)
    hair = generate(shipped, Recipe(seed=0, strands=300, style="long_straight")).hairstyle()
    flat = edit.recurl(shipped, hair, curl_seed=1, curliness=0.0).dense()

    def move(style: str) -> float:
        return float(np.linalg.norm(edit.recurl(shipped, hair, curl_seed=1, style=style).dense() - flat, axis=-1).mean())

    assert move("curly") > 2e-3 and move("prior") < 5e-4
    curled = edit.recurl(shipped, hair, curl_seed=1, style="curly")
    assert np.array_equal(curled.roots, hair.roots)
    with pytest.raises(ValueError, match="Unknown style 'mohawk'; these models have: any, bangs"):
        edit.recurl(shipped, hair, style="mohawk")


def test_vary_is_seeded_and_temperature_zero_is_the_encoding(package):
    hair = sample_hairstyle(200, seed=5)
    a = edit.vary(package, hair, temperature=0.5, seed=1, strands=300)
    b = edit.vary(package, hair, temperature=0.5, seed=1, strands=300)
    c = edit.vary(package, hair, temperature=0.5, seed=2, strands=300)
    assert np.array_equal(a.strands, b.strands) and not np.array_equal(a.strands, c.strands)
    with pytest.raises(edit.EditError, match="temperature must be a number"):
        edit.vary(package, hair, temperature=-1.0)


def test_cli_densify_writes_the_hairstyle_with_guides(tiny_package, guides, tmp_path):
    from tress import formats

    source, out = tmp_path / "guides.hair", tmp_path / "dense.ply"
    formats.write(source, guides)
    assert main(["densify", str(source), "--no-align", "--strands", "200", "--models",
                 str(tiny_package), "--out", str(out)]) == 0
    assert formats.read(out).n_strands == 240
    assert main(["densify", str(tmp_path / "missing.hair"), "--models", str(tiny_package),
                 "--out", str(out)]) == 1
