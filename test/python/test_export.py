import os

import cv2
import numpy as np
import onnx
import torch

from conftest import DATA
from training.export import compare_with_opencv, metadata, read_metadata, to_onnx
from training.model import OUTPUT_NAMES, StairNetV3
from training.preprocess import normalize_rgb

METADATA_KEYS = {"stairnet.width", "stairnet.input_size", "stairnet.color_order",
                 "stairnet.mean", "stairnet.std", "stairnet.scale", "stairnet.class_names",
                 "stairnet.training_data", "stairnet.metrics"}


def test_export_loads_in_opencv_and_matches_torch(tmp_path):
    torch.manual_seed(1)
    model = StairNetV3(0.0625, 64).eval()
    path = str(tmp_path / "m.onnx")
    proto = to_onnx(model, 64, path, metadata(0.0625, 64, "unit test", {"iou": 0.5}))
    assert not [n for n in proto.graph.node if n.op_type == "Identity"]
    assert proto.opset_import[0].version == 11
    assert [i.name for i in proto.graph.input] == ["image"]
    assert [d.dim_value for d in proto.graph.input[0].type.tensor_type.shape.dim] == [1, 3, 64, 64]
    assert [o.name for o in proto.graph.output] == list(OUTPUT_NAMES)
    meta = read_metadata(path)
    assert set(meta) == METADATA_KEYS
    assert meta["stairnet.color_order"] == "RGB" and meta["stairnet.mean"] == "0.5,0.5,0.5"
    assert meta["stairnet.scale"] == "0.00392156862745098"
    assert meta["stairnet.class_names"] == "background,riser,tread"
    diffs = compare_with_opencv(model, path, 64)
    assert max(diffs.values()) < 1e-4, diffs


def test_committed_tiny_models():
    tiny = os.path.join(DATA, "tiny_stairnet.onnx")
    assert os.path.getsize(tiny) < 600_000
    assert set(read_metadata(tiny)) == METADATA_KEYS
    net = cv2.dnn.readNetFromONNX(tiny)
    fs = cv2.FileStorage(os.path.join(DATA, "tiny_stairnet_io.yml"), cv2.FILE_STORAGE_READ)
    rgb = fs.getNode("input_rgb").mat()
    assert rgb.shape == (128, 128, 3) and rgb.dtype == np.uint8
    net.setInput(normalize_rgb(rgb)[None], "image")
    for name, out in zip(OUTPUT_NAMES, net.forward(list(OUTPUT_NAMES))):
        want = fs.getNode(name).mat()
        got = out[0].reshape(out.shape[1] * out.shape[2], out.shape[3])
        assert got.shape == want.shape, name
        assert np.abs(got - want).max() < 1e-4, name

    wrong = onnx.load(os.path.join(DATA, "tiny_wrong_shape.onnx"))
    assert [o.name for o in wrong.graph.output] == list(OUTPUT_NAMES)
    loc = cv2.dnn.readNetFromONNX(os.path.join(DATA, "tiny_wrong_shape.onnx"))
    loc.setInput(np.zeros((1, 3, 128, 128), np.float32), "image")
    assert loc.forward("loc_convex").shape == (1, 3, 16, 8)
    missing = onnx.load(os.path.join(DATA, "tiny_missing_output.onnx"))
    assert [o.name for o in missing.graph.output] == list(OUTPUT_NAMES[:5])
