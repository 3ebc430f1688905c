import json
import math
import os

import pytest
import torch

from training import evaluate, export, train
from training.dataset import StairDataset
from training.loss import adapt_location_weights, line_loss, stairnet_loss
from training.model import StairNetV3


def test_line_loss_weights_by_hand():
    conf = torch.tensor([[[[0.5, 0.2]]]])
    conf_t = torch.tensor([[[[1.0, 0.0]]]])
    mask = torch.tensor([[[[1.0, 0.0]]]])
    loc = torch.zeros(1, 4, 1, 2)
    loc_t = torch.zeros(1, 4, 1, 2)
    loc_t[0, :, 0, 0] = torch.tensor([0.2, 0.4, 0.0, 0.0])
    loc_t[0, :, 0, 1] = 1.0  # negative cell: ignored by the location term
    conf_term, loc_term = line_loss(conf, loc, conf_t, loc_t, mask, 10.0, 5.0)
    assert float(conf_term) == pytest.approx((15 * 0.25 + 5 * 0.04) / 2)
    assert float(loc_term) == pytest.approx((10 * 0.04 / 2 + 5 * 0.16 / 2) / 2)


def test_location_weight_rule():
    assert adapt_location_weights(0.1, 0.1) == (10.0, 10.0)
    lx, ly = adapt_location_weights(0.3, 0.1)
    assert lx == pytest.approx(15.0) and ly == pytest.approx(5.0)
    assert adapt_location_weights(1.0, 0.0) == (18.0, 2.0)
    assert adapt_location_weights(0.0, 0.0) == (10.0, 10.0)


def test_a_few_adam_steps_lower_the_loss(tiny_dataset):
    torch.manual_seed(0)
    data = StairDataset(tiny_dataset, 64)
    batch = {k: torch.stack([data[i][k] for i in range(2)]) for k in data[0]}
    model = StairNetV3(0.0625, 64).train()
    optimizer = torch.optim.Adam(model.parameters(), lr=3e-3)
    losses = []
    for _ in range(6):
        loss, parts = stairnet_loss(model(batch["image"]), batch)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        losses.append(float(loss))
    assert set(parts) == {"convex_conf", "convex_loc", "concave_conf", "concave_loc",
                          "segmentation", "depth"}
    assert all(math.isfinite(v) for v in losses)
    assert losses[-1] < 0.9 * losses[0]


def test_train_resume_export_evaluate(tiny_dataset, tmp_path, capsys):
    out = str(tmp_path / "run")
    common = ["--data", tiny_dataset, "--width", "0.0625", "--input-size", "64",
              "--batch-size", "2", "--device", "cpu", "--out", out, "--workers", "0",
              "--threads", "1"]
    train.main(common + ["--epochs", "1"])
    for name in ("last.pt", "best.pt", "curves.png", "history.json"):
        assert os.path.exists(os.path.join(out, name)), name
    train.main(common + ["--epochs", "2", "--resume", os.path.join(out, "last.pt")])
    history = json.load(open(os.path.join(out, "history.json")))
    assert [h["epoch"] for h in history] == [1, 2]
    assert "resumed" in capsys.readouterr().out

    onnx_path = str(tmp_path / "model.onnx")
    export.export_checkpoint(os.path.join(out, "best.pt"), onnx_path, verify=False)
    meta = export.read_metadata(onnx_path)
    assert meta["stairnet.input_size"] == "64" and meta["stairnet.width"] == "0.0625"
    assert set(json.loads(meta["stairnet.metrics"])) == {"precision", "recall", "iou",
                                                         "pa", "mpa"}
    result = evaluate.evaluate_onnx(onnx_path, tiny_dataset, progress=False)
    assert result["images"] == 4 and 0 <= result["pa"] <= 1


def test_fine_tune_starts_from_the_weights_with_a_fresh_schedule(tiny_dataset, tmp_path, capsys):
    first, tuned = str(tmp_path / "first"), str(tmp_path / "tuned")
    common = ["--data", tiny_dataset, "--width", "0.0625", "--input-size", "64",
              "--batch-size", "2", "--device", "cpu", "--workers", "0", "--threads", "1"]
    train.main(common + ["--epochs", "2", "--out", first])
    source = torch.load(os.path.join(first, "last.pt"), map_location="cpu")
    train.main(common + ["--epochs", "1", "--out", tuned, "--init",
                         os.path.join(first, "last.pt"), "--lr", "0"])
    tuned_ckpt = torch.load(os.path.join(tuned, "last.pt"), map_location="cpu")
    assert tuned_ckpt["epoch"] == 1  # the count restarts
    assert [h["epoch"] for h in tuned_ckpt["history"]] == [1]
    assert os.path.exists(os.path.join(tuned, "best.pt"))  # best IoU restarts too
    # lr 0: Adam leaves the weights alone, so they are the source's (BatchNorm running stats
    # move in train mode, so compare the convolution weights only).
    for name, value in source["model"].items():
        if name.endswith("weight") and value.dim() == 4:
            assert torch.equal(value, tuned_ckpt["model"][name]), name
    assert "fine-tuning from" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        train.main(common + ["--epochs", "1", "--out", tuned, "--init", os.path.join(first, "last.pt"),
                             "--resume", os.path.join(first, "last.pt")])
