import numpy as np
import pytest

from training.metrics import Metrics


def batch_and_outputs():
    """One image, grid 2 x 2, segmentation 2 x 3 pixels; every value chosen by hand."""
    mask_convex = np.array([[[[1, 1], [0, 0]]]], np.float32)
    mask_concave = np.array([[[[0, 0], [1, 0]]]], np.float32)
    loc_t = np.zeros((1, 4, 2, 2), np.float32)
    loc_t[0, :, 0, 0] = (0.0, 0.5, 1.0, 0.5)
    batch = {"mask_convex": mask_convex, "mask_concave": mask_concave,
             "loc_convex": loc_t, "loc_concave": np.zeros((1, 4, 2, 2), np.float32),
             "seg": np.array([[[0, 0, 1], [1, 2, 2]]])}
    conf_convex = np.array([[[[0.9, 0.4], [0.5, 0.1]]]], np.float32)   # TP, FN, FP, TN
    conf_concave = np.array([[[[0.2, 0.7], [0.6, 0.0]]]], np.float32)  # TN, FP, TP, TN
    loc_convex = loc_t.copy()
    loc_convex[0, :, 0, 0] = (0.1, 0.5, 0.8, 0.2)   # |dx| = .1, .2   |dy| = 0, .3
    loc_concave = np.zeros((1, 4, 2, 2), np.float32)
    seg_pred = np.array([[0, 1, 1], [1, 2, 0]])      # correct: 1 of 2 bg, 2/2 riser, 1/2 tread
    seg_logits = np.eye(3, dtype=np.float32)[seg_pred].transpose(2, 0, 1)[None]
    return (conf_convex, loc_convex, conf_concave, loc_concave, seg_logits, None), batch


def test_metrics_on_hand_made_predictions():
    outputs, batch = batch_and_outputs()
    m = Metrics()
    m.update(outputs, batch)
    r = m.result()
    # TP 2, FP 2, FN 1
    assert r["precision"] == pytest.approx(2 / 4)
    assert r["recall"] == pytest.approx(2 / 3)
    assert r["iou"] == pytest.approx(2 / 5)
    assert r["pa"] == pytest.approx(4 / 6)
    assert r["mpa"] == pytest.approx((1 / 2 + 1 + 1 / 2) / 3)
    # GT cells: convex (0,0), (0,1), concave (1,0): x errors .1, .2 (+ 0 0 0 0), y 0 .3 ...
    assert r["loc_err_x"] == pytest.approx((0.1 + 0.2) / 6)
    assert r["loc_err_y"] == pytest.approx((0.0 + 0.3) / 6)


def test_metrics_accumulate_over_images_and_skip_absent_classes():
    outputs, batch = batch_and_outputs()
    batch["seg"] = np.array([[[0, 0, 0], [2, 2, 2]]])  # no riser in the ground truth
    m = Metrics()
    m.update(outputs, batch)
    m.update(outputs, batch)
    r = m.result()
    assert r["iou"] == pytest.approx(4 / 10)
    # background: pred 0,1,1 -> 1/3 correct; tread: pred 1,2,0 -> 1/3
    assert r["mpa"] == pytest.approx((1 / 3 + 1 / 3) / 2)
    assert r["pa"] == pytest.approx(2 / 6)
