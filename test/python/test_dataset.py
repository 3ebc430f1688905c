import os

import cv2
import numpy as np
import pytest
import torch

from training import dataset as ds
from training.dataset import DatasetError, StairDataset, gray_to_classes
from training.labels import encode_lines
from training.preprocess import to_input


def test_reads_layout_and_normalizes(tiny_dataset):
    data = StairDataset(tiny_dataset, 128)
    assert len(data) == 4
    item = data[0]
    assert item["image"].shape == (3, 128, 128) and item["image"].dtype == torch.float32
    assert -1 <= float(item["image"].min()) and float(item["image"].max()) <= 1
    assert item["depth"].shape == (1, 128, 128) and float(item["depth"].max()) <= 1
    assert set(np.unique(item["seg"].numpy())) == {0, 1, 2}
    assert item["conf_convex"].shape == (1, 16, 8) and item["loc_concave"].shape == (4, 16, 8)
    assert item["mask_convex"].sum() > 0 and item["mask_concave"].sum() > 0
    # RGB order: the fixture's red channel is the x gradient.
    bgr = cv2.imread(os.path.join(tiny_dataset, "images", "sample_000.jpg"))
    np.testing.assert_allclose(item["image"].numpy(), to_input(bgr), atol=1e-6)
    assert item["image"][0, 0, -1] > item["image"][2, 0, -1]


def test_resizes_images_and_scales_lines(tiny_dataset):
    data = StairDataset(tiny_dataset, 64)
    item = data[1]
    assert item["image"].shape == (3, 64, 64) and item["seg"].shape == (64, 64)
    lines = ds.read_lines(os.path.join(tiny_dataset, "labels", "sample_001.txt"))
    half = [(c, x1 / 2, y1 / 2, x2 / 2, y2 / 2) for c, x1, y1, x2, y2 in lines]
    np.testing.assert_array_equal(item["loc_convex"].numpy(),
                                  encode_lines(half, 64)["convex"][1])


def test_flip_is_consistent(tiny_dataset, monkeypatch):
    data = StairDataset(tiny_dataset, 128, flip=True)
    monkeypatch.setattr(ds.random, "random", lambda: 0.9)
    plain = data[2]
    monkeypatch.setattr(ds.random, "random", lambda: 0.1)
    flipped = data[2]
    for key in ("image", "depth"):
        np.testing.assert_array_equal(flipped[key].numpy(), plain[key].numpy()[..., ::-1])
    np.testing.assert_array_equal(flipped["seg"].numpy(), plain["seg"].numpy()[:, ::-1])
    for name in ("convex", "concave"):
        np.testing.assert_allclose(flipped["conf_" + name].numpy(),
                                   plain["conf_" + name].numpy()[..., ::-1], atol=1e-6)
        mask = plain["mask_" + name].numpy()[0]
        np.testing.assert_array_equal(flipped["mask_" + name].numpy()[0], mask[:, ::-1])
        # Lines are not vertical here: mirrored x, and left/right endpoints swap.
        p, f = plain["loc_" + name].numpy(), flipped["loc_" + name].numpy()[..., ::-1]
        on = mask > 0
        np.testing.assert_allclose(f[0][on], 1 - p[2][on], atol=1e-6)
        np.testing.assert_allclose(f[1][on], p[3][on], atol=1e-6)
        np.testing.assert_allclose(f[2][on], 1 - p[0][on], atol=1e-6)
        np.testing.assert_allclose(f[3][on], p[1][on], atol=1e-6)


def test_labels_are_encoded_once(tiny_dataset, monkeypatch):
    data = StairDataset(tiny_dataset, 128, flip=True)
    monkeypatch.setattr(ds, "encode_lines", lambda *a: pytest.fail("re-encoded labels"))
    for i in range(len(data)):
        data[i]


@pytest.mark.parametrize("sub,ext", [("depthes", ".png"), ("segmentation", ".png"),
                                     ("labels", ".txt")])
def test_missing_file_is_named(tiny_dataset, sub, ext):
    path = os.path.join(tiny_dataset, sub, "sample_002" + ext)
    os.remove(path)
    with pytest.raises(DatasetError, match=path):
        StairDataset(tiny_dataset, 128)


def test_orphan_and_mismatched_files_are_named(tiny_dataset):
    orphan = os.path.join(tiny_dataset, "labels", "extra.txt")
    open(orphan, "w").close()
    with pytest.raises(DatasetError, match=orphan):
        StairDataset(tiny_dataset, 128)
    os.remove(orphan)
    depth = os.path.join(tiny_dataset, "depthes", "sample_001.png")
    cv2.imwrite(depth, np.zeros((100, 128), np.uint8))
    data = StairDataset(tiny_dataset, 128)
    with pytest.raises(DatasetError, match=depth):
        data[1]


def test_bad_label_line_is_named(tiny_dataset):
    path = os.path.join(tiny_dataset, "labels", "sample_000.txt")
    with open(path, "a") as f:
        f.write("0 1 2 3\n")
    with pytest.raises(DatasetError, match=path + ":3"):
        StairDataset(tiny_dataset, 128)


def test_palette_is_a_parameter():
    gray = np.array([[0, 128, 255, 127, 250, 3]], np.uint8)
    assert gray_to_classes(gray, (0, 128, 255)).tolist() == [[0, 1, 2, 1, 2, 0]]
    assert gray_to_classes(gray, (255, 0, 128)).tolist() == [[1, 2, 0, 2, 0, 1]]
