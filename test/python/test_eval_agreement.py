"""The C++ evaluator (stairnet_eval, the deployed pipeline) and the Python one
(training.evaluate, cv2.dnn) agree on the paper metrics within 0.1 points on a small generated
set, for the tiny random model, a random model whose outputs straddle the decision thresholds,
and the demo model when it exists.

The binaries are found through $STAIRNET_BIN_DIR, else the catkin workspace
(build/ws/devel/lib/stairnet_ros), else any build/**/devel/lib/stairnet_ros or core-only build
folder build/*/; the test is skipped, saying so, only when none holds both tools.
"""

import glob
import json
import os
import subprocess

import numpy as np
import pytest
import torch

from conftest import DATA, REPO, find_binary_dir

TOOLS = ("stairnet_synth", "stairnet_eval")
METRICS = ("precision", "recall", "iou", "pa", "mpa")
TOLERANCE_POINTS = 0.1
DEMO_MODEL = os.path.join(REPO, "models", "stairnet_v3_demo.onnx")


BIN_DIR = find_binary_dir(TOOLS)
pytestmark = pytest.mark.skipif(
    BIN_DIR is None, reason="stairnet_synth and stairnet_eval are not built (set "
    "STAIRNET_BIN_DIR or run `make build`); searched build/ws/devel/lib/stairnet_ros, "
    "build/**/devel/lib/stairnet_ros and build/*/")


def run_tool(name, *args):
    result = subprocess.run([os.path.join(BIN_DIR, name), *map(str, args)],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, f"{name} failed:\n{result.stdout}\n{result.stderr}"
    return result.stdout


@pytest.fixture(scope="module")
def generated_sets(tmp_path_factory):
    """Generated samples at the public layout's 512 px, and at 96 px (so that the tiny model's
    128 px input enlarges instead of shrinking them)."""
    root = tmp_path_factory.mktemp("eval_sets")
    sets = {}
    for size, count in ((512, 6), (96, 6)):
        folder = root / f"synth_{size}"
        run_tool("stairnet_synth", "dataset", "--out", folder, "--count", count, "--seed", 21,
                 "--size", size)
        sets[size] = str(folder)
    return sets


@pytest.fixture(scope="module")
def spread_model(generated_sets, tmp_path_factory):
    """A tiny random StairNetV3 whose confidence and segmentation outputs vary a lot. Random
    weights alone give outputs within 1e-2 of each other (and one segmentation class
    everywhere), which cannot tell thresholds or argmax rules apart. So, calibrated on a few of
    the generated images: each confidence head's last layer is rescaled to pre-activations of
    mean 0 and std 2, and the segmentation decoder's last layer is replaced by three projections
    of its input's two principal components, so that each class wins somewhere."""
    import cv2

    from training.export import metadata, to_onnx
    from training.model import StairNetV3
    from training.preprocess import resize_square, to_input

    size = 128
    torch.manual_seed(3)
    model = StairNetV3(3 / 64, size).eval()
    images = sorted(glob.glob(os.path.join(generated_sets[512], "images", "*.jpg")))[:3]
    calibration = torch.from_numpy(np.stack([
        to_input(resize_square(cv2.imread(p), size, cv2.INTER_AREA)) for p in images]))
    conf_layers = [model.convex_head.conf[1], model.concave_head.conf[1]]
    seg_layer = model.seg_decoder.up4[1]
    captured = {}

    def capture(key):
        return lambda module, inputs, output: captured.__setitem__(key, (inputs[0], output))

    hooks = [layer.register_forward_hook(capture(i)) for i, layer in enumerate(conf_layers)]
    hooks.append(seg_layer.register_forward_hook(capture("seg")))
    with torch.no_grad():
        model(calibration)
        for hook in hooks:
            hook.remove()
        for i, layer in enumerate(conf_layers):
            out = captured[i][1]
            gain = 2.0 / out.std().clamp_min(1e-6)
            layer.weight.mul_(gain)
            layer.bias.copy_((layer.bias - out.mean()) * gain)
        features = captured["seg"][0].double().permute(1, 0, 2, 3).flatten(1)  # C x N
        mean = features.mean(1, keepdim=True)
        eigenvalues, eigenvectors = torch.linalg.eigh(torch.cov(features))
        # The two strongest principal directions, scaled to unit variance; three logits at
        # 120 degrees to each other in that plane each win about a third of the pixels.
        principal = (eigenvectors[:, -2:] * eigenvalues[-2:].clamp_min(1e-12).rsqrt()).T
        angles = torch.tensor([0.0, 2.0, 4.0], dtype=torch.float64) * np.pi / 3.0 + 0.3
        directions = torch.stack([angles.cos(), angles.sin()], 1)  # 3 x 2
        weight = 2.0 * directions @ principal  # 3 x C
        seg_layer.weight.copy_(weight.view(3, -1, 1, 1).float())
        seg_layer.bias.copy_((-weight @ mean).view(3).float())
    path = str(tmp_path_factory.mktemp("models") / "spread_stairnet.onnx")
    to_onnx(model, size, path, metadata(3 / 64, size, "test_eval_agreement spread model"))
    return path


def evaluate_both(model, data, tmp_path):
    from training.evaluate import evaluate_onnx

    cpp_json = tmp_path / "cpp.json"
    run_tool("stairnet_eval", "--model", model, "--data", data, "--json", cpp_json, "--quiet")
    with open(cpp_json) as f:
        cpp = json.load(f)
    python = evaluate_onnx(model, data, progress=False)
    return cpp, python


def assert_agree(cpp, python):
    assert cpp["images"] == python["images"]
    assert cpp["input_size"] == python["input_size"]
    for key in METRICS:
        diff = 100.0 * abs(cpp[key] - python[key])
        assert diff <= TOLERANCE_POINTS, (
            f"{key}: stairnet_eval {100 * cpp[key]:.3f} vs training.evaluate "
            f"{100 * python[key]:.3f} (differ by {diff:.3f} points)")
    for key in ("loc_err_x", "loc_err_y"):
        assert cpp[key] == pytest.approx(python[key], abs=1e-4), key


@pytest.mark.parametrize("size", [512, 96])
def test_tiny_model_agrees(generated_sets, size, tmp_path):
    cpp, python = evaluate_both(os.path.join(DATA, "tiny_stairnet.onnx"), generated_sets[size],
                                tmp_path)
    assert cpp["images"] == 6
    assert_agree(cpp, python)


@pytest.mark.parametrize("size", [512, 96])
def test_spread_model_agrees(generated_sets, spread_model, size, tmp_path):
    cpp, python = evaluate_both(spread_model, generated_sets[size], tmp_path)
    # The comparison only means something when every count and class is exercised.
    assert cpp["true_positives"] > 0 and cpp["false_positives"] > 0
    assert cpp["false_negatives"] > 0
    confusion = np.array(cpp["confusion"])
    assert (confusion.sum(0) > 0).all(), f"a class is never predicted: {confusion}"
    assert (confusion.sum(1) > 0).all(), f"a class is missing from the ground truth: {confusion}"
    assert_agree(cpp, python)


@pytest.mark.skipif(not os.path.exists(DEMO_MODEL),
                    reason="models/stairnet_v3_demo.onnx does not exist yet "
                    "(scripts/train_demo_model.sh makes it)")
def test_demo_model_agrees(generated_sets, tmp_path):
    cpp, python = evaluate_both(DEMO_MODEL, generated_sets[512], tmp_path)
    assert_agree(cpp, python)
