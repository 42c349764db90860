import json
import math

import numpy as np
import pytest

from tress.cli import main
from tress.learn.config import EvalConfig, TrainConfig
from tress.learn.evaluate import clump_similarity, evaluate, generation_scores
from tress.learn.report import TABLE_ROWS, markdown
from tress.learn.train import Trainer

pytestmark = pytest.mark.usefixtures("one_torch_thread")


@pytest.fixture(scope="module")
def trained(tiny_dataset, tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    cfg = TrainConfig(steps=3, batch=2, guides=16, dense=32, log_every=1)
    Trainer(tiny_dataset, out, cfg, progress=False).run()
    return out


def test_generation_scores_of_perfect_and_disjoint_samples():
    # Two samples equal to the two references: nothing to tell apart, every reference covered.
    same = np.array([[0, 5, 0, 5], [5, 0, 5, 0], [0, 5, 0, 5], [5, 0, 5, 0]], float) * 1e-4
    scores = generation_scores(same, 2)
    assert scores["mmd"] == 0 and scores["cov"] == 1 and scores["one_nna"] == 0
    # Samples far from the references (and collapsed onto one reference): 1-NNA 1, COV 1/2.
    far = np.array([[0, 1, 9, 8], [1, 0, 9, 8], [9, 9, 0, 5], [8, 8, 5, 0]], float) * 1e-4
    scores = generation_scores(far, 2)
    assert scores["one_nna"] == 1 and scores["cov"] == 0.5 and scores["mmd"] == pytest.approx(8.5)


def test_evaluate_reports_every_table(trained, tiny_dataset):
    from tress.learn.train import load_model

    model, _ = load_model(trained / "checkpoint.pt")
    report = evaluate(model, tiny_dataset, EvalConfig(guides=16, dense=64, sample_strands=32))
    rec, gen = report["reconstruction"], report["generation"]
    assert report["test_hairstyles"] == 1 and gen["samples"] == 1
    for key in ("guide_to_input_guides", "guide_to_dense_hair", "dense_learned",
                "dense_nearest_guide", "dense_nearest_true_guide", "curl_mae", "curl_mae_zero",
                "curl_amplitude_ratio"):
        assert math.isfinite(rec[key]["mean"]) and rec[key]["mean"] >= 0, key
    assert rec["dense_nearest_true_guide"]["mean"] > 0
    for key in ("inside_head", "inside_head_1mm", "inside_head_raw", "roots_off_scalp"):
        assert 0 <= gen[key] <= 1, key
    for key in ("cov", "one_nna"):  # over several sets of samples
        assert gen[key]["n"] > 1 and 0 <= gen[key]["min"] <= gen[key]["mean"] <= gen[key]["max"] <= 1, key
    assert gen["inside_head"] <= gen["inside_head_raw"]
    # Real training hairstyles in place of samples: the yardstick, drawn several times.
    data = report["generation_data"]
    assert data["cov"]["n"] > 1 and 0 <= data["cov"]["min"] <= data["cov"]["mean"] <= data["cov"]["max"] <= 1
    assert data["mmd"]["mean"] > 0 and 0 <= data["one_nna"]["mean"] <= 1
    for key in ("clump_similarity", "clump_similarity_data"):
        assert -1 <= gen[key] <= 1, key
    for key in ("curly_share", "curly_share_data"):
        assert 0 <= gen[key] <= 1, key
    table = markdown({"small": report})
    assert "Table 3: densified CD" in table and table.count("\n") == 2 + len(TABLE_ROWS)


def test_clump_similarity_tells_shared_phases_from_strand_by_strand_ones():
    rng = np.random.default_rng(0)
    root = rng.uniform(0, 1, (400, 3))
    basis = rng.normal(size=(2, 32, 3))
    shared = np.floor(root[:, 0] * 4)  # four slabs, one phase each
    phase = shared * 2.0
    clumped = np.cos(phase)[:, None, None] * basis[0] + np.sin(phase)[:, None, None] * basis[1]
    own = rng.uniform(0, 2 * np.pi, 400)
    loose = np.cos(own)[:, None, None] * basis[0] + np.sin(own)[:, None, None] * basis[1]
    assert clump_similarity(clumped, root) > 0.7
    assert abs(clump_similarity(loose, root)) < 0.2


def test_eval_command_writes_json_and_markdown(trained, tiny_dataset, tmp_path, capsys):
    args = ["eval", "--checkpoint", str(trained / "checkpoint.pt"), "--data", str(tiny_dataset),
            "--out", str(tmp_path), "--guides", "16", "--dense", "64", "--sample-strands", "32",
            "--json"]
    assert main(args) == 0
    report = json.loads(capsys.readouterr().out)
    assert list(report) == ["small"] and report["small"]["step"] == 3
    assert json.loads((tmp_path / "eval.json").read_text()) == report
    assert (tmp_path / "eval.md").read_text().startswith("| metric | small |")
    assert main(["eval", "--checkpoint", str(tmp_path / "missing.pt"), "--data",
                 str(tiny_dataset)]) == 1
    assert "No checkpoint" in capsys.readouterr().err


def test_eval_curls_reports_table_5_by_style_over_every_split_asked(trained, tiny_dataset, capsys):
    """The tiny dataset's coily and curly hairstyles, wherever the split put them: each style's
    Table 5 ratio is its mean MAE over its mean zero-MAE (one hairstyle: its own ratio)."""
    from tress.data.build import load_card

    card = load_card(tiny_dataset)
    curly = {name.split("_", 1)[1] for split in ("train", "val", "test")
             for name in card["splits"][split]["names"]} & {"curly", "coily"}
    assert main(["eval-curls", "--checkpoint", str(trained / "checkpoint.pt"), "--data", str(tiny_dataset),
                 "--splits", "train,val,test", "--dense", "64", "--json"]) == 0
    table = json.loads(capsys.readouterr().out)
    assert set(table) == curly == {"curly", "coily"}
    for row in table.values():
        assert len(row["hairstyles"]) == len(row["per_hairstyle"]) == 1
        assert row["mae_over_zero"] == pytest.approx(row["per_hairstyle"][0]) and row["amplitude"] > 0
    assert main(["eval-curls", "--checkpoint", str(trained / "checkpoint.pt"), "--data", str(tiny_dataset),
                 "--splits", "val", "--dense", "64", "--json"]) == 0
    assert set(json.loads(capsys.readouterr().out)) <= curly


def test_sample_command_writes_dense_strands_and_flagged_guides(trained, tmp_path, capsys):
    from tress import formats

    out = tmp_path / "s.npz"
    args = ["sample", "--checkpoint", str(trained / "checkpoint.pt"), "--seed", "3",
            "--strands", "50", "--guides", "8", "--out", str(out)]
    assert main(args) == 0
    hair = formats.read(out)
    assert hair.n_strands == 58 and hair.guide.sum() == 8 and not hair.guide[:50].any()
    assert np.isfinite(hair.points).all() and hair.counts.min() == 100
    again = tmp_path / "t.npz"
    assert main(args[:-1] + [str(again)]) == 0
    assert np.array_equal(formats.read(again).points, hair.points)  # seeded
    for mode in ("show", "hide", "only"):
        assert main(["render", str(out), "--out", str(tmp_path / f"{mode}.png"), "--guides", mode,
                     "--views", "side"]) == 0
    assert main(args[:-2] + ["--strands", "0", "--out", str(out)]) == 1
    assert "--strands must be" in capsys.readouterr().err


def test_face_crossing_counts_strands_that_hang_in_front_of_the_face():
    from tress.learn.evaluate import face_crossing

    behind = np.stack([np.zeros(10), np.linspace(1.85, 1.6, 10), np.full(10, -0.1)], 1)  # down the back
    front = np.stack([np.zeros(10), np.linspace(1.85, 1.6, 10), np.full(10, 0.13)], 1)  # over the eyes
    beside = front + [0.09, 0, 0]  # past the temple
    assert face_crossing(np.stack([behind, front, beside, behind])) == 0.25


def test_evaluate_with_a_style_prior_reports_recognition_and_the_any_prior(trained, tiny_dataset):
    from tress.learn.train import load_model
    from tress.runtime.style_prior import StylePrior

    model, _ = load_model(trained / "checkpoint.pt")
    z, k = model.cfg.latent, model.cfg.curl_latent_size
    prior = StylePrior(("a", "b"), np.array([0, 1]), np.ones(2), np.zeros((2, z), np.float32),
                       np.ones((2, z), np.float32), np.zeros((2, k), np.float32), np.ones((2, k), np.float32))
    report = evaluate(model, tiny_dataset, EvalConfig(guides=16, dense=64, sample_strands=32, style_samples=2),
                      prior)["styles"]
    assert set(report["recognition"]) == {"a", "b"}
    # The tiny dataset's styles are not "a" or "b": nothing is recognised as asked.
    assert report["recognised_min"] == 0 and all(len(r["as"]) == 2 for r in report["recognition"].values())
    assert report["any_draws"] == 8 and 1 <= report["any_styles_reached"] <= 4
    assert 0 <= report["face_crossing"] <= 1
    # `any`'s generation figures are the mean over independent sets of samples, with their range.
    one_nna = report["any"]["one_nna"]
    assert one_nna["n"] == EvalConfig().draws and 0 <= one_nna["min"] <= one_nna["mean"] <= one_nna["max"] <= 1
    assert "Styles: styles among 44 draws of any" in markdown({"m": {"styles": report}})
