import base64
import json
import os
from pathlib import Path

import numpy as np
import pytest
import torch

from tress import formats
from tress.formats import FormatError
from tress.runtime import sampler
from tress.runtime.generate import Recipe, RecipeError
from tress.runtime.torch_generate import density_roots_torch
from tress_export.error_vectors import PAGE_FORMATS, error_vectors
from tress_export.vectors import compose_vectors, decode, example_density, sampler_vectors

VECTORS = Path(__file__).resolve().parents[1] / "vectors"


def test_pcg32_matches_the_reference_implementation():
    # pcg32-demo (pcg-random.org): pcg32_srandom_r(&rng, 42, 54), first six outputs.
    words = sampler.PCG32(42, 54).words(6)
    assert [hex(w) for w in words] == ["0xa15c02b7", "0x7b47f409", "0xba1d3330", "0x83d2f293",
                                       "0xbfa4784b", "0xcbed606e"]


def test_bulk_words_equal_one_at_a_time():
    bulk = sampler.PCG32(9, 3).words(500)
    g = sampler.PCG32(9, 3)
    single = np.concatenate([g.words(1) for _ in range(200)] + [g.words(300)])
    np.testing.assert_array_equal(bulk, single)


def test_the_python_sampler_reproduces_tests_vectors_exactly():
    stored = json.loads((VECTORS / "sampler.json").read_text())
    fresh = sampler_vectors()
    for case, again in zip(stored["cases"], fresh["cases"]):
        for key in ("words_stream_1", "uniforms_stream_1", "normals_stream_1", "roots_stream_2"):
            np.testing.assert_array_equal(decode(case[key]), decode(again[key]), err_msg=key)
    assert len(decode(stored["cases"][0]["normals_stream_1"])) == 1000
    np.testing.assert_array_equal(decode(stored["density"]), example_density())
    # The style prior's draws (docs/sampler.md, Style priors): z and a style's curl, bit for bit.
    assert len(stored["styles"]["cases"]) == len(fresh["styles"]["cases"]) > 0
    for case, again in zip(stored["styles"]["cases"], fresh["styles"]["cases"]):
        assert (case["seed"], case["style"]) == (again["seed"], again["style"])
        np.testing.assert_array_equal(decode(case["z"]), decode(again["z"]), err_msg=case["style"])
        assert (case["curl"] is None) == (again["curl"] is None) == (case["style"] == "prior")
        if case["curl"] is not None:
            np.testing.assert_array_equal(decode(case["curl"]), decode(again["curl"]))


def test_compose_vectors_are_current():
    stored = json.loads((VECTORS / "compose.json").read_text())
    for case, again in zip(stored["cases"], compose_vectors()["cases"]):
        np.testing.assert_array_equal(decode(case["strands"]), decode(again["strands"]))


def test_normals_and_uniforms_have_the_right_distribution():
    n = sampler.PCG32(1, 1).normals(100_000)
    assert abs(n.mean()) < 0.01 and abs(n.std() - 1) < 0.01
    u = sampler.PCG32(1, 2).uniforms(100_000)
    assert u.min() >= 0 and u.max() < 1 and abs(u.mean() - 0.5) < 0.005
    assert np.all(u * 2**24 == np.round(u * 2**24))  # multiples of 2^-24


def test_roots_follow_the_torch_rule_and_skip_empty_cells():
    density = example_density()
    uniforms = sampler.PCG32(5, 2).uniforms(3 * 4000).reshape(-1, 3)
    uv = sampler.density_roots(density, uniforms)
    expected = density_roots_torch(torch.from_numpy(density)[None], uniform=torch.from_numpy(uniforms)[None])[0]
    np.testing.assert_allclose(uv, expected.numpy(), atol=1e-7)
    cells = (np.floor(uv[:, 1] * 8) * 16 + np.floor(uv[:, 0] * 16)).astype(int)
    assert (density.reshape(-1)[cells] > 0).all()


def test_streams_are_independent_and_seeds_checked():
    assert not np.array_equal(sampler.PCG32(1, 1).words(8), sampler.PCG32(1, 2).words(8))
    assert not np.array_equal(sampler.PCG32(1, 1).words(8), sampler.PCG32(2, 1).words(8))
    for bad in (-1, 2**32, 1.5, True, "3"):
        with pytest.raises(ValueError, match="must be an integer in 0..4294967295"):
            sampler.PCG32(bad, 1)
    with pytest.raises(ValueError, match="positive total"):
        sampler.density_roots(np.zeros((4, 4)), np.zeros((1, 3)))


def test_closest_guide_vectors_are_current():
    from tress_export.vectors import closest_guide_vectors

    stored = json.loads((VECTORS / "closest_guides.json").read_text())
    assert stored == json.loads(json.dumps(closest_guide_vectors()))


def test_format_files_are_current(tmp_path):
    from tress_export.vectors import FILE_FORMATS, format_files

    format_files(tmp_path)
    for name in [f"sample{ext}" for ext in FILE_FORMATS] + ["sample.json"]:
        assert (VECTORS / "files" / name).read_bytes() == (tmp_path / name).read_bytes(), name


def test_error_vectors_are_current():
    stored = json.loads((VECTORS / "errors.json").read_text())
    assert stored == json.loads(json.dumps(error_vectors()))  # a changed message must regenerate it


def test_error_vectors_raise_their_errors(tmp_path):
    stored = json.loads((VECTORS / "errors.json").read_text())
    for case in stored["files"]:
        assert Path(case["name"]).suffix in PAGE_FORMATS
        path = tmp_path / case["name"]
        path.write_bytes(base64.b64decode(case["bytes"]))
        with pytest.raises(FormatError) as info:
            formats.read(path)
        assert str(info.value) == os.path.join(tmp_path, case["message"])  # named by its path here
    for case in stored["recipes"]:
        with pytest.raises(RecipeError) as info:
            Recipe.from_json(case["recipe"])
        assert str(info.value) == case["message"]
