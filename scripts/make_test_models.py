#!/usr/bin/env python3
"""Write the small ONNX models and the reference input/output file the C++ tests use.

    /usr/bin/python3 scripts/make_test_models.py [--out test/data]

* tiny_stairnet.onnx       random-weight StairNetV3 (width 3/64, input 128 -> grid 16 x 8),
                           exported by training.export, metadata included
* tiny_wrong_shape.onnx    the six output names, but loc_convex has 3 channels
* tiny_missing_output.onnx no `depth` output
* tiny_stairnet_io.yml     cv2.FileStorage: `input_rgb` (128 x 128 x 3 uint8, RGB order) and
                           the six PyTorch outputs for it, each as a 2-D float matrix
                           (channels * rows, cols), plus `input_size`

Everything is seeded, so reruns give the same weights and reference outputs.
"""

import argparse
import os
import sys

import cv2
import numpy as np
import torch
from torch import nn

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from training.export import compare_with_opencv, metadata, to_onnx  # noqa: E402
from training.model import OUTPUT_NAMES, StairNetV3  # noqa: E402
from training.preprocess import normalize_rgb  # noqa: E402

SEED = 0
TINY_WIDTH = 3 / 64      # keeps the file around 0.55 MB
TINY_SIZE = 128
PROVENANCE = "random weights (scripts/make_test_models.py, seed 0)"


def randomize_batchnorm(model, generator):
    """Non-trivial BN statistics, so the export's BN handling is actually exercised."""
    for m in model.modules():
        if isinstance(m, nn.BatchNorm2d):
            n = m.num_features
            m.running_mean.copy_(torch.rand(n, generator=generator) * 0.2 - 0.1)
            m.running_var.copy_(torch.rand(n, generator=generator) + 0.5)
            m.weight.data.copy_(torch.rand(n, generator=generator) + 0.5)
            m.bias.data.copy_(torch.rand(n, generator=generator) * 0.2 - 0.1)


class FakeHeads(nn.Module):
    """Tiny net with StairNet-like outputs; `loc_channels` and `with_depth` break them."""

    def __init__(self, size, loc_channels=4, with_depth=True):
        super().__init__()
        rows, cols = size // 8, size // 16
        self.pool = nn.AdaptiveAvgPool2d((rows, cols))
        self.conf_convex = nn.Conv2d(3, 1, 1)
        self.loc_convex = nn.Conv2d(3, loc_channels, 1)
        self.conf_concave = nn.Conv2d(3, 1, 1)
        self.loc_concave = nn.Conv2d(3, 4, 1)
        self.segmentation = nn.Conv2d(3, 3, 3, padding=1)
        self.depth = nn.Conv2d(3, 1, 3, padding=1) if with_depth else None

    def forward(self, x):
        g = self.pool(x)
        outs = [torch.sigmoid(self.conf_convex(g)), torch.sigmoid(self.loc_convex(g)),
                torch.sigmoid(self.conf_concave(g)), torch.sigmoid(self.loc_concave(g)),
                self.segmentation(x)]
        if self.depth is not None:
            outs.append(torch.sigmoid(self.depth(x)))
        return tuple(outs)


def test_pattern(size):
    """Deterministic RGB image with stair-like horizontal bands and gradients."""
    y, x = np.mgrid[0:size, 0:size]
    r = (x * 2) % 256
    g = np.where((y // 12) % 2 == 0, 200, 40) + (x // 8)
    b = (x + 3 * y) % 256
    return np.stack([r, g, b], -1).astype(np.uint8)


def write_io(model, path):
    rgb = test_pattern(TINY_SIZE)
    with torch.no_grad():
        outputs = model.eval()(torch.from_numpy(normalize_rgb(rgb))[None])
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
    fs.write("input_size", TINY_SIZE)
    fs.write("input_rgb", rgb)
    for name, out in zip(OUTPUT_NAMES, outputs):
        a = out[0].numpy()
        fs.write(name, np.ascontiguousarray(a.reshape(a.shape[0] * a.shape[1], a.shape[2])))
    fs.release()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..",
                                                      "test", "data"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    torch.manual_seed(SEED)
    generator = torch.Generator().manual_seed(SEED)

    model = StairNetV3(TINY_WIDTH, TINY_SIZE)
    randomize_batchnorm(model, generator)
    model.eval()
    tiny = os.path.join(args.out, "tiny_stairnet.onnx")
    to_onnx(model, TINY_SIZE, tiny, metadata(TINY_WIDTH, TINY_SIZE, PROVENANCE))
    worst = max(compare_with_opencv(model, tiny, TINY_SIZE).values())
    if not worst < 1e-4:
        raise SystemExit(f"{tiny}: cv2.dnn differs from torch by {worst}")
    write_io(model, os.path.join(args.out, "tiny_stairnet_io.yml"))

    broken = {"tiny_wrong_shape.onnx": (FakeHeads(TINY_SIZE, loc_channels=3), OUTPUT_NAMES),
              "tiny_missing_output.onnx": (FakeHeads(TINY_SIZE, with_depth=False),
                                           OUTPUT_NAMES[:5])}
    for filename, (net, names) in broken.items():
        to_onnx(net, TINY_SIZE, os.path.join(args.out, filename),
                metadata(TINY_WIDTH, TINY_SIZE, f"broken test model: {filename}"), names)

    for filename in ("tiny_stairnet.onnx", "tiny_stairnet_io.yml", *broken):
        path = os.path.join(args.out, filename)
        print(f"wrote {os.path.normpath(path)} ({os.path.getsize(path)} bytes)")
    print(f"tiny_stairnet: cv2.dnn vs torch max abs diff {worst:.3g}")


if __name__ == "__main__":
    main()
