"""Shared test setup: repo root on sys.path, one torch thread, a tiny dataset writer, the C++
tools' folder."""

import glob
import os
import sys

import cv2
import numpy as np
import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
if REPO not in sys.path:
    sys.path.insert(0, REPO)

import torch  # noqa: E402

torch.set_num_threads(1)

DATA = os.path.join(REPO, "test", "data")


def find_binary_dir(tools):
    """The folder holding all of `tools` (C++ executables): $STAIRNET_BIN_DIR, else the catkin
    workspace (build/ws/devel/lib/stairnet_ros), else any build/**/devel/lib/stairnet_ros or
    core-only build folder build/*/; None when none holds them."""
    candidates = []
    if os.environ.get("STAIRNET_BIN_DIR"):
        candidates.append(os.environ["STAIRNET_BIN_DIR"])
    candidates.append(os.path.join(REPO, "build", "ws", "devel", "lib", "stairnet_ros"))
    candidates += sorted(glob.glob(os.path.join(REPO, "build", "**", "devel", "lib",
                                                "stairnet_ros"), recursive=True))
    candidates += sorted(glob.glob(os.path.join(REPO, "build", "*")))
    for folder in candidates:
        if all(os.access(os.path.join(folder, t), os.X_OK) for t in tools):
            return folder
    return None


def write_dataset(root, count=4, size=128, seed=0):
    """A few samples in the public dataset layout: banded stairs-like images, a depth
    gradient, a 0/128/255 segmentation and two lines (one of each type) per image."""
    rng = np.random.default_rng(seed)
    for sub in ("images", "depthes", "segmentation", "labels"):
        os.makedirs(os.path.join(root, sub), exist_ok=True)
    names = []
    for i in range(count):
        name = f"sample_{i:03d}"
        y, x = np.mgrid[0:size, 0:size]
        edge = int(size * rng.uniform(0.3, 0.6))
        rgb = np.zeros((size, size, 3), np.uint8)
        rgb[..., 0] = (x * 255 // size).astype(np.uint8)
        rgb[..., 1] = np.where(y < edge, 60, 200).astype(np.uint8)
        rgb[..., 2] = rng.integers(0, 50, (size, size), dtype=np.uint8)
        depth = (255 * (1 - y / size)).astype(np.uint8)
        seg = np.where(y < edge, 128, 255).astype(np.uint8)
        seg[:, : size // 8] = 0
        cv2.imwrite(os.path.join(root, "images", name + ".jpg"),
                    cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
        cv2.imwrite(os.path.join(root, "depthes", name + ".png"), depth)
        cv2.imwrite(os.path.join(root, "segmentation", name + ".png"), seg)
        x1, x2 = size * 0.1, size * rng.uniform(0.6, 0.95)
        with open(os.path.join(root, "labels", name + ".txt"), "w") as f:
            f.write(f"0 {x1:.2f} {edge:.2f} {x2:.2f} {edge + 2.5:.2f}\n")
            f.write(f"1 {x2:.2f} {size * 0.8:.2f} {x1 + 3:.2f} {size * 0.78:.2f}\n")
        names.append(name)
    return names


@pytest.fixture
def tiny_dataset(tmp_path):
    root = str(tmp_path / "data")
    write_dataset(root)
    return root
