#!/usr/bin/env python3
"""Forward pass of StairNetV3: OpenCV DNN against PyTorch eager on the CPU, side by side.

    python3 scripts/bench_forward.py [--widths 0.25 0.5] [--sizes 256 512] [--threads 1 2]
                                     [--repeats 5] [--json build/bench_forward.json]

For each width and input size: one randomly initialized model (torch seed 0) is exported to ONNX
by training.export (what the node loads), and the same weights run in PyTorch eager
(torch.no_grad, eval mode) and in cv2.dnn (the OpenCV DNN the C++ node links) on the same input.
Both libraries get the same thread count (cv2.setNumThreads, torch.set_num_threads; one interop
thread), for each count given (default 1: on a machine shared with other jobs, PyTorch's OpenMP
workers spin at barriers and a 2-thread run can be 10-20 times slower than a 1-thread one, which
would measure the load, not the library). Runs alternate between the two libraries, so that a
background load slows both alike; the ratio is the median of the per-round ratios
PyTorch / OpenCV. The largest absolute output difference is reported too, to show that both
computed the same network.
"""

import argparse
import json
import os
import statistics
import sys
import tempfile
import time

import cv2
import numpy as np
import torch

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
if REPO not in sys.path:
    sys.path.insert(0, REPO)

from training.export import INPUT_NAME, metadata, to_onnx  # noqa: E402
from training.model import OUTPUT_NAMES, StairNetV3, count_parameters  # noqa: E402


def time_call(function):
    start = time.perf_counter()
    result = function()
    return (time.perf_counter() - start) * 1e3, result


def bench_one(width, size, repeats, folder):
    torch.manual_seed(0)
    model = StairNetV3(width, size).eval()
    path = os.path.join(folder, f"stairnet_w{width}_s{size}.onnx")
    to_onnx(model, size, path, metadata(width, size, "bench_forward: random weights"))
    net = cv2.dnn.readNetFromONNX(path)
    net.setPreferableBackend(cv2.dnn.DNN_BACKEND_OPENCV)
    net.setPreferableTarget(cv2.dnn.DNN_TARGET_CPU)
    x = np.random.default_rng(1).uniform(-1, 1, (1, 3, size, size)).astype(np.float32)
    x_torch = torch.from_numpy(x)

    def run_torch():
        with torch.no_grad():
            return [t.numpy() for t in model(x_torch)]

    def run_opencv():
        net.setInput(x, INPUT_NAME)
        return net.forward(list(OUTPUT_NAMES))

    # Warm-up: OpenCV allocates its layer buffers and PyTorch its allocator pools on the first run.
    expected = run_torch()
    got = run_opencv()
    max_diff = max(float(np.abs(e - g).max()) for e, g in zip(expected, got))
    torch_ms, opencv_ms = [], []
    for round_index in range(repeats):
        # Alternate which library goes first, so neither always runs right after the other.
        order = (run_torch, run_opencv) if round_index % 2 == 0 else (run_opencv, run_torch)
        for function in order:
            ms, _ = time_call(function)
            (torch_ms if function is run_torch else opencv_ms).append(ms)
    ratios = [t / o for t, o in zip(torch_ms, opencv_ms)]
    return {
        "width": width,
        "input_size": size,
        "parameters": count_parameters(model),
        "repeats": repeats,
        "opencv_ms": opencv_ms,
        "torch_ms": torch_ms,
        "opencv_median_ms": statistics.median(opencv_ms),
        "torch_median_ms": statistics.median(torch_ms),
        "ratio_torch_over_opencv": statistics.median(ratios),
        "max_abs_output_diff": max_diff,
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--widths", type=float, nargs="+", default=[0.25, 0.5])
    parser.add_argument("--sizes", type=int, nargs="+", default=[256, 512])
    parser.add_argument("--threads", type=int, nargs="+", default=[1])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", help="write the results to this JSON file")
    args = parser.parse_args(argv)

    torch.set_num_interop_threads(1)
    results = {
        "opencv_version": cv2.__version__,
        "torch_version": torch.__version__,
        "runs": [],
    }
    with tempfile.TemporaryDirectory(prefix="bench_forward_") as folder:
        for threads in args.threads:
            torch.set_num_threads(threads)
            cv2.setNumThreads(threads)
            for width in args.widths:
                for size in args.sizes:
                    run = bench_one(width, size, args.repeats, folder)
                    run["threads"] = {"opencv": cv2.getNumThreads(),
                                      "torch": torch.get_num_threads()}
                    results["runs"].append(run)
                    print(f"forward width {width} input {size}, {threads} thread(s): OpenCV DNN "
                          f"{run['opencv_median_ms']:.1f} ms, PyTorch eager "
                          f"{run['torch_median_ms']:.1f} ms, PyTorch / OpenCV "
                          f"{run['ratio_torch_over_opencv']:.2f} (max |diff| "
                          f"{run['max_abs_output_diff']:.1e})", flush=True)
    if args.json:
        os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)
    return results


if __name__ == "__main__":
    main()
