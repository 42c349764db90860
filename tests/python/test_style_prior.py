"""Style priors: fitting, the sampler's draw, recipes that carry a style, and the shipped styles."""
import json

import numpy as np
import pytest

from tress.core.spectral import compose
from tress.learn.style_fit import fit
from tress.runtime import sampler
from tress.runtime.generate import Recipe, RecipeError, generate, package_keep_out
from tress.runtime.package import ModelPackage, default_models_dir
from tress.runtime.style_prior import StyleError, StylePrior, latents
from tress_export.vectors import example_styles


def two_sided_styles(n: int = 20, z: int = 6):
    """Style 0 has two modes (a side part either way), style 1 one; curls differ by style."""
    rng = np.random.default_rng(0)
    side = np.where(np.arange(n) % 2 == 0, 3.0, -3.0)
    mu = np.concatenate([side[:, None] * np.eye(z)[0] + 0.1 * rng.standard_normal((n, z)),
                         5.0 * np.eye(z)[1] + 0.2 * rng.standard_normal((n, z))])
    style = np.repeat([0, 1], n)
    curl = np.where(style[:, None] == 1, [1.0, 2.0, 0.5], [0.0, -3.0, 0.0]) + 0.1 * rng.standard_normal((2 * n, 3))
    face = np.where(style == 1, 0.0, 0.05)  # the side part's hairstyles hang hair over the face
    return mu.astype(np.float32), style, curl.astype(np.float32), face


def test_fit_finds_both_modes_of_a_two_sided_style_and_each_style_curl():
    mu, style, curl, face = two_sided_styles()
    prior = fit(mu, style, curl, face, ("side_part", "curly"), components=2)
    assert prior.fringe == ("side_part",) and prior.clears_face("curly") and not prior.clears_face("side_part")
    assert not prior.clears_face(None)  # N(0, I): no style, no face keep-out
    sided = prior.z_mean[prior.style == 0][:, 0]
    assert sorted(np.sign(sided)) == [-1, 1] and np.all(np.abs(np.abs(sided) - 3.0) < 0.2)
    for s in (0, 1):
        assert prior.weight[prior.style == s].sum() == pytest.approx(1.0)
    # A cluster's spread is its own (0.1 or 0.2 here), pulled a little towards the others'.
    assert np.all(prior.z_scale[prior.style == 0] < 0.2)
    np.testing.assert_allclose(prior.curl_mean[prior.style == 1], [[1.0, 2.0, 0.5]] * 2, atol=0.1)
    assert np.all(prior.curl_scale < 0.2)
    # Too few hairstyles for two clusters: one; for any cluster: the style is left out.
    few = fit(mu[:23], style[:23], curl[:23], face[:23], ("side_part", "curly"), components=2)
    assert few.names == ("side_part", "curly") and list(few.style) == [0, 0, 1]
    with pytest.warns(UserWarning, match="'curly' has 1 training hairstyles"):
        assert fit(mu[:21], style[:21], curl[:21], face[:21], ("side_part", "curly")).names == ("side_part",)


def test_latents_follow_the_specification_and_name_what_is_missing():
    prior = example_styles()
    e, zc = sampler.latent(5, 8), sampler.latent(9, 3, sampler.STREAM_CURL)
    z, g, drawn = latents(prior, "bob", 5, e, zc)
    assert drawn == "bob"
    c = [0, 1][sampler.style_component(prior.weight[[0, 1]], 5)]
    np.testing.assert_array_equal(z, prior.z_mean[c] + prior.z_scale[c] * e)
    np.testing.assert_array_equal(g, prior.curl_mean[c] + prior.curl_scale[c] * zc)
    z, g, drawn = latents(prior, "prior", 5, e, zc)
    assert z is e and g is None and drawn is None
    # The weight-0 component of "wavy" is never drawn, over many seeds; "any" reaches the others.
    component = lambda style, s: int(np.flatnonzero(  # noqa: E731
        (prior.z_mean == latents(prior, style, s, np.zeros(8, np.float32), zc)[0]).all(1))[0])
    assert {component("wavy", s) for s in range(200)} == {4}
    assert {component("any", s) for s in range(200)} == {0, 1, 2, 4}
    with pytest.raises(StyleError, match="Unknown style 'coily'; these models have: any, bob, curly, wavy, prior"):
        latents(prior, "coily", 5, e, zc)
    assert latents(None, "any", 5, e, zc) == (e, None, None)
    with pytest.raises(StyleError, match="no style prior"):
        latents(None, "bob", 5, e, zc)


def test_the_package_file_round_trips(tmp_path):
    prior = example_styles()
    prior.rows().astype("<f4").tofile(tmp_path / "style_prior.bin")
    back = StylePrior.read(tmp_path / "style_prior.bin", prior.manifest("style_prior.bin"), 8, 3)
    for key in ("style", "weight", "z_mean", "z_scale", "curl_mean", "curl_scale"):
        np.testing.assert_array_equal(getattr(back, key), getattr(prior, key))
    assert back.names == prior.names and back.fringe == prior.fringe == ("curly",)
    state = StylePrior.from_state(json.loads(json.dumps(prior.state())))
    np.testing.assert_array_equal(state.z_scale, prior.z_scale)
    assert state.fringe == prior.fringe
    with pytest.raises(ValueError, match="which styles have a fringe.*fit-styles"):
        StylePrior.from_state({k: v for k, v in prior.state().items() if k != "fringe"})
    with pytest.raises(ValueError, match="expected 5 components x 24"):
        StylePrior.read(tmp_path / "style_prior.bin", prior.manifest("style_prior.bin"), 9, 3)


def test_recipes_carry_a_style_and_read_version_1_as_the_paper_prior():
    recipe = Recipe(seed=3, style="curly")
    assert Recipe.from_json(json.loads(json.dumps(recipe.to_json()))) == recipe
    assert recipe.to_json()["version"] == 2 and Recipe().style == "any"
    old = {"format": "tress-recipe", "version": 1, "seed": 3, "strands": 10, "curliness": 1.0,
           "curl_seed": 0, "temperature": 1.0, "guides": 512, "model_id": ""}
    assert Recipe.from_json(old).style == "prior"
    with pytest.raises(RecipeError, match="Unknown recipe fields: style"):
        Recipe.from_json({**old, "style": "curly"})
    with pytest.raises(RecipeError, match="style must be a style name"):
        Recipe(style="Curly Hair")
    with pytest.raises(RecipeError, match="reads versions 1 and 2"):
        Recipe.from_json({**old, "version": 3})


def test_shipped_styles_are_what_they_say():
    """A curly style curls and a short one does not: the style's curl reaches the strands."""
    from tress.learn.evaluate import CURLY_SHARE, curl_share

    package = ModelPackage(default_models_dir())
    assert package.style_prior is not None and "curly" in package.style_prior.names
    shares = {style: [curl_share(generate(package, Recipe(seed=s, strands=300, style=style)).strands)
                      for s in range(3)] for style in ("curly", "short")}
    # The groomer's curly hair has shares 0.36-0.61; a sample may fall a little short of the
    # classifier's line (CURLY_SHARE) and still be curly, straight hair stays near 0.
    assert np.median(shares["curly"]) > CURLY_SHARE and min(shares["curly"]) > 0.2 and max(shares["short"]) < 0.05
    lengths = {style: np.median(np.linalg.norm(np.diff(generate(package, Recipe(seed=1, strands=300, style=style))
                                                       .strands, axis=1), axis=2).sum(1))
               for style in ("buzz", "long_straight")}
    assert lengths["buzz"] < 0.1 < 0.3 < lengths["long_straight"]
    with pytest.raises(RecipeError, match="Unknown style 'mohawk'"):
        generate(package, Recipe(style="mohawk", strands=10))


def test_shipped_styles_without_a_fringe_keep_the_face_clear():
    """A side part's blurred front strands are turned aside of the face; bangs keep theirs."""
    from tress.learn.evaluate import face_crossing

    package = ModelPackage(default_models_dir())
    assert package.style_prior.fringe == ("bangs",)
    for seed in range(3):
        assert face_crossing(generate(package, Recipe(seed=seed, strands=2000, style="side_part")).strands) == 0
    assert face_crossing(generate(package, Recipe(seed=0, strands=2000, style="bangs")).strands) > 0.02
    # N(0, I) has no style to say whether it has a fringe: no face keep-out.
    prior = generate(package, Recipe(seed=0, strands=2000, style="prior"))
    assert (prior.strands == package_keep_out(package, compose(prior.dense_root, prior.dense_low,
                                                               prior.dense_high).astype(np.float32))).all()
