import json
import math
import os
import subprocess
import sys
from dataclasses import replace

import pytest
import torch

from tress.cli import main
from tress.learn.config import TrainConfig
from tress.learn.train import CHECKPOINT, LOG, MODEL, PLOT, Trainer, TrainingError, load_checkpoint, load_model

pytestmark = pytest.mark.usefixtures("one_torch_thread")

# Small draws keep a step at a few tens of milliseconds.
QUICK = TrainConfig(steps=20, batch=2, guides=32, dense=64, checkpoint_every=100, log_every=5)


def _weights(trainer):
    return {k: v.clone() for k, v in trainer.model.state_dict().items()}


def test_thirty_steps_on_one_hairstyle_halve_the_loss(tiny_dataset, tmp_path):
    cfg = replace(QUICK, steps=30, batch=1, lr=1e-3, final_lr=1e-3)
    trainer = Trainer(tiny_dataset, tmp_path, cfg, progress=False)
    trainer.train_set.names = trainer.train_set.names[:1]
    first = trainer.train_step(trainer.batch(0))[0].total.item()
    while trainer.step < 30:
        last = trainer.train_step(trainer.batch(trainer.step))[0].total.item()
    assert last < 0.5 * first, (first, last)


def test_ten_steps_resume_ten_steps_equals_twenty_straight(tiny_dataset, tmp_path):
    straight = Trainer(tiny_dataset, tmp_path / "straight", QUICK, progress=False)
    straight.run()
    cut = Trainer(tiny_dataset, tmp_path / "cut", QUICK, progress=False)
    cut.run(until=10)
    assert load_checkpoint(tmp_path / "cut" / CHECKPOINT)["step"] == 10
    resumed = Trainer(tiny_dataset, tmp_path / "cut", QUICK, resume=True, progress=False)
    assert resumed.step == 10
    resumed.run()
    a, b = _weights(straight), _weights(resumed)
    assert max((a[k] - b[k]).abs().max().item() for k in a) <= 1e-6
    # The training lines agree line for line (the resumed run's log has no duplicated steps;
    # the cut run also validated when it stopped at step 10).
    rows = lambda run: [{k: v for k, v in r.items() if k != "seconds"}  # noqa: E731
                        for r in map(json.loads, (tmp_path / run / LOG).read_text().splitlines())
                        if "split" not in r]
    assert rows("straight") == rows("cut") and [r["step"] for r in rows("cut")] == [5, 10, 15, 20]
    assert (tmp_path / "cut" / PLOT).stat().st_size > 1000
    model, ckpt = load_model(tmp_path / "cut" / MODEL)  # the finished run's weights-only file
    assert ckpt["step"] == 20 and "optimizer" not in ckpt
    assert all(torch.equal(model.state_dict()[k], b[k]) for k in b)


def test_data_order_is_a_function_of_the_step(tiny_dataset, tmp_path):
    trainer = Trainer(tiny_dataset, tmp_path, QUICK, progress=False)
    per_epoch = len(trainer.train_set) // QUICK.batch
    epoch = [i for s in range(per_epoch) for i in trainer.batch_indices(s)]
    assert sorted(epoch) == list(range(len(trainer.train_set)))  # each hairstyle once an epoch
    assert trainer.batch_indices(per_epoch) != trainer.batch_indices(0) or per_epoch == 1
    again = Trainer(tiny_dataset, tmp_path / "b", QUICK, progress=False)
    torch.testing.assert_close(trainer.batch(3), again.batch(3), rtol=0, atol=0)


def test_repeat_draws_a_style_that_many_times_an_epoch(tiny_dataset, tmp_path):
    plain = Trainer(tiny_dataset, tmp_path / "a", QUICK, progress=False)
    style = plain.train_set.names[0].split("_", 1)[1]
    times = {i: 3 if n.endswith("_" + style) else 1 for i, n in enumerate(plain.train_set.names)}
    trainer = Trainer(tiny_dataset, tmp_path / "b", replace(QUICK, repeat=f"{style}=3"), progress=False)
    per_epoch = sum(times.values()) // QUICK.batch
    epoch = [i for s in range(per_epoch) for i in trainer.batch_indices(s)]
    counted = {i: epoch.count(i) for i in times}
    if sum(times.values()) % QUICK.batch == 0:  # an epoch's batches hold every repeat
        assert counted == times
    assert counted[0] >= 2 and max(counted.values()) <= 3


def test_repeat_and_kl_weight_are_checked_and_reach_the_model(tiny_dataset, tmp_path):
    with pytest.raises(ValueError, match="style=N"):
        replace(QUICK, repeat="ponytail")
    with pytest.raises(ValueError, match="style=N"):
        replace(QUICK, repeat="ponytail=-1")
    with pytest.raises(TrainingError, match=r"not styles of .*\(.*\)"):
        Trainer(tiny_dataset, tmp_path / "a", replace(QUICK, repeat="mohawk=2"), progress=False)
    with pytest.raises(ValueError, match="kl_weight"):
        replace(QUICK, kl_weight=-1.0)
    trainer = Trainer(tiny_dataset, tmp_path / "b", replace(QUICK, kl_weight=1e-5), progress=False)
    assert trainer.model.cfg.kl_weight == 1e-5
    assert Trainer(tiny_dataset, tmp_path / "c", QUICK, progress=False).model.cfg.kl_weight == 1e-4


def test_nan_in_a_batch_stops_with_the_message_and_keeps_the_checkpoint(tiny_dataset, tmp_path):
    cfg = replace(QUICK, checkpoint_every=3)
    trainer = Trainer(tiny_dataset, tmp_path, cfg, progress=False)
    clean = trainer.batch

    def poisoned(step):
        batch = clean(step)
        if step == 5:
            batch["guide_low"][0, 0, 3, 1] = math.nan
        return batch

    trainer.batch = poisoned
    with pytest.raises(TrainingError, match=r"Non-finite loss at step 5 .*last good checkpoint is "
                                            r".*checkpoint.pt \(step 3\)"):
        trainer.run()
    assert trainer.step == 5  # the optimiser did not move on the bad batch
    model, ckpt = load_model(tmp_path / CHECKPOINT)
    assert ckpt["step"] == 3
    assert all(torch.isfinite(p).all() for p in model.parameters())
    resumed = Trainer(tiny_dataset, tmp_path, cfg, resume=True, progress=False)
    assert resumed.step == 3


def test_a_stop_request_checkpoints_at_the_step_boundary(tiny_dataset, tmp_path):
    trainer = Trainer(tiny_dataset, tmp_path, QUICK, progress=False)
    clean = trainer.batch

    def interrupted(step):
        if step == 4:
            trainer._request_stop(2, None)  # what SIGINT does
        return clean(step)

    trainer.batch = interrupted
    with pytest.raises(KeyboardInterrupt):
        trainer.run()
    assert load_checkpoint(tmp_path / CHECKPOINT)["step"] == 5


def test_run_folder_and_resume_guards(tiny_dataset, tmp_path):
    Trainer(tiny_dataset, tmp_path, replace(QUICK, steps=2), progress=False).run()
    with pytest.raises(TrainingError, match="exists: pass --resume"):
        Trainer(tiny_dataset, tmp_path, QUICK, progress=False)
    with pytest.raises(TrainingError, match=r"cannot change \['lr'\]"):
        Trainer(tiny_dataset, tmp_path, replace(QUICK, steps=2, lr=1e-3), resume=True, progress=False)
    with pytest.raises(TrainingError, match="No checkpoint"):
        Trainer(tiny_dataset, tmp_path / "none", QUICK, resume=True, progress=False)
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / CHECKPOINT).write_bytes(b"not a checkpoint")
    with pytest.raises(TrainingError, match="not a readable checkpoint"):
        load_checkpoint(tmp_path / "bad" / CHECKPOINT)
    with pytest.raises(ValueError, match="final_lr"):
        TrainConfig(lr=1e-4, final_lr=1e-3)


def test_init_copies_matching_weights_and_keeps_new_parts_fresh(tiny_dataset, tmp_path):
    source = Trainer(tiny_dataset, tmp_path / "source", replace(QUICK, steps=2), progress=False)
    source.run()
    # The same configuration without the curl shape network and neighbour attention: what an
    # older checkpoint holds.
    old = source.model.state_dict()
    trimmed = {k: v for k, v in old.items() if not k.startswith(("curls.shape.", "densifier.score."))}
    ckpt = load_checkpoint(tmp_path / "source" / CHECKPOINT)
    torch.save({**ckpt, "model": trimmed}, tmp_path / "old.pt")
    tuned = Trainer(tiny_dataset, tmp_path / "tuned", replace(QUICK, seed=1, init=str(tmp_path / "old.pt")),
                    progress=False)
    fresh = tuned.initialise(tmp_path / "old.pt")
    assert fresh and all(k.startswith(("curls.shape.", "densifier.score.")) for k in fresh)
    mine = tuned.model.state_dict()
    assert all(torch.equal(mine[k], v) for k, v in trimmed.items())
    assert not all(torch.equal(mine[k], old[k]) for k in fresh)  # seed 1's initialisation
    assert tuned.step == 0
    # init_fresh: a module retrained from scratch though the checkpoint has it.
    again = Trainer(tiny_dataset, tmp_path / "again", replace(QUICK, seed=1, init=str(tmp_path / "old.pt"),
                                                              init_fresh="curls"), progress=False)
    fresh = again.initialise(tmp_path / "old.pt")
    assert {k for k in trimmed if k.startswith("curls.")} <= set(fresh)
    assert not any(k.startswith("guides.") for k in fresh)


def test_init_grows_an_output_layer_with_zero_rows(tiny_dataset, tmp_path):
    """A checkpoint from before the curls' overtones: its curl shape network gave 4 numbers a
    strand. Its rows come across and the new ones start at zero, so the curls start as its own."""
    source = Trainer(tiny_dataset, tmp_path / "source", replace(QUICK, steps=1), progress=False)
    source.run()
    old = source.model.state_dict()
    last = max((k for k in old if k.startswith("curls.shape.layers.") and k.endswith(".weight")),
               key=lambda k: int(k.split(".")[3]))
    bias = last.replace("weight", "bias")
    trimmed = {**old, last: old[last][:4].clone(), bias: old[bias][:4].clone()}
    torch.save({**load_checkpoint(tmp_path / "source" / CHECKPOINT), "model": trimmed}, tmp_path / "old.pt")
    tuned = Trainer(tiny_dataset, tmp_path / "tuned", replace(QUICK, seed=1), progress=False)
    assert set(tuned.initialise(tmp_path / "old.pt")) == {last, bias}
    mine = tuned.model.state_dict()
    for k in (last, bias):
        assert torch.equal(mine[k][:4], trimmed[k]) and not mine[k][4:].any()


def test_a_checkpoint_of_the_earlier_curl_vae_is_refused_by_name(tiny_dataset, tmp_path):
    trainer = Trainer(tiny_dataset, tmp_path / "run", replace(QUICK, steps=1), progress=False)
    trainer.run()
    ckpt = load_checkpoint(tmp_path / "run" / CHECKPOINT)
    ckpt["model_config"] = {**ckpt["model_config"], "curl_grid": 32, "curl_spatial": 16}
    torch.save(ckpt, tmp_path / "old.pt")
    with pytest.raises(TrainingError, match=r"old.pt was written by an earlier Tress whose model had "
                                            r"curl_grid, curl_spatial .* --init-fresh curls"):
        load_model(tmp_path / "old.pt")


def test_train_only_moves_the_named_module_and_freezes_the_rest(tiny_dataset, tmp_path):
    trainer = Trainer(tiny_dataset, tmp_path, replace(QUICK, train_only="curls"), progress=False)
    before = _weights(trainer)
    trainer.train_step(trainer.batch(0))
    after = trainer.model.state_dict()
    moved = {k.split(".")[0] for k in before if not torch.equal(before[k], after[k])}
    assert moved == {"curls"}
    assert not any(p.requires_grad for p in trainer.model.guides.parameters())
    with pytest.raises(TrainingError, match=r"train_only names \['hair'\], not modules"):
        Trainer(tiny_dataset, tmp_path / "bad", replace(QUICK, train_only="curls, hair"), progress=False)


def test_learning_rate_decays_exponentially_to_the_final_rate():
    cfg = TrainConfig(steps=101)
    assert cfg.lr_at(0) == pytest.approx(3e-4)
    assert cfg.lr_at(50) == pytest.approx(3e-5)
    assert cfg.lr_at(100) == pytest.approx(3e-6)


def test_train_command_writes_the_run_folder(tiny_dataset, tmp_path, capsys):
    args = ["train", "--data", str(tiny_dataset), "--out", str(tmp_path / "run"), "--steps", "3",
            "--batch", "2", "--guides", "16", "--dense", "16", "--log-every", "1", "--json"]
    assert main(args) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["step"] == 3 and math.isfinite(report["losses"]["total"])
    lines = (tmp_path / "run" / LOG).read_text().splitlines()
    assert [json.loads(line)["step"] for line in lines] == [1, 2, 3, 3]  # + the final validation
    assert json.loads(lines[-1])["split"] == "val"
    assert main(args) == 1  # the run folder exists
    assert "exists: pass --resume" in capsys.readouterr().err
    assert main(args[:-1] + ["--resume", "--steps", "4"]) == 0
    assert load_checkpoint(tmp_path / "run" / CHECKPOINT)["step"] == 4


def test_torchrun_with_two_processes_trains_and_writes_once(tiny_dataset, tmp_path):
    """DistributedDataParallel on CPU (gloo): two ranks share each batch; rank 0 writes."""
    out = tmp_path / "ddp"
    cmd = [sys.executable, "-m", "torch.distributed.run", "--nproc_per_node", "2", "-m", "tress.cli",
           "train", "--data", str(tiny_dataset), "--out", str(out), "--steps", "2", "--batch", "2",
           "--guides", "16", "--dense", "16", "--log-every", "1", "--threads", "1"]
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=300,
                            env={**os.environ, "OMP_NUM_THREADS": "1"})
    assert result.returncode == 0, result.stderr[-2000:]
    assert result.stdout.count("step 2 of 2") == 1  # one report, from rank 0
    rows = [json.loads(line) for line in (out / LOG).read_text().splitlines()]
    assert [r["step"] for r in rows] == [1, 2, 2]
    model, ckpt = load_model(out / MODEL)
    assert ckpt["step"] == 2 and all(torch.isfinite(p).all() for p in model.parameters())
