#!/usr/bin/env python3
"""The real-frame check of a StairNet ONNX model on test/data/real/kinect_v2_stairs.

    /usr/bin/python3 scripts/real_frame_check.py [--model models/stairnet_v3_demo.onnx]
        [--detect build/ws/devel/lib/stairnet_ros/stairnet_detect] [--out DIR] [--json OUT]

Runs the C++ pipeline (stairnet_detect: the node's preprocessing, cv2.dnn inference, line
decoding and linking, mask) on both frames and reports:

* frame 0001: how many of the five nosings (annotations.json, drawn by eye) come out as one
  whole line: a single convex line within 8 px of at least 75 % of the nosing's length. A
  nosing covered only by several shorter lines counts as broken. Convex lines near no nosing
  are counted as off the stair.
* frame 0000: the share of floor pixels and of the person's pixels (leg and shoes, annotated
  polygons) the mask labels tread. Floor pixels come from the depth: a pixel is floor when its
  point (z K^-1 [u v 1], frames.json's intrinsics) lies within 3 cm of the floor's height along
  frames.json's gravity-up vector; the floor's height is the lowest height held by at least 5 %
  of the valid pixels (1 cm bins). Pixels inside the person polygons are not floor.

The target (issue text): all five nosings whole; at most 10 % of floor and of leg as tread.
With --out, writes NAME_check.png: the annotated output with the reference nosings (green)
and the floor (yellow outline) and person (magenta outline) masks.
"""

import argparse
import json
import os
import re
import subprocess
import tempfile

import cv2
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FRAMES = os.path.join(ROOT, "test", "data", "real", "kinect_v2_stairs")
LINE = re.compile(r"^\s+(convex|concave)\s+\(\s*([-\d.]+),\s*([-\d.]+)\)\s+-\s+\(\s*([-\d.]+),\s*([-\d.]+)\)")
NEAR_PX = 8.0
WHOLE_SHARE = 0.75
FLOOR_BAND_M = 0.03
TREAD = 2


def detect(detect_bin, model, name, work):
    image = os.path.join(FRAMES, name + "_rgb.png")
    mask_path = os.path.join(work, name + "_mask.png")
    annotated = os.path.join(work, name + "_annotated.png")
    out = subprocess.run([detect_bin, "--model", model, "--image", image, "--mask", mask_path,
                          "--out", annotated], check=True, capture_output=True, text=True).stdout
    lines = []
    for row in out.splitlines():
        match = LINE.match(row)
        if match:
            lines.append((match.group(1), np.array([float(v) for v in match.groups()[1:]])))
    return lines, cv2.imread(mask_path, cv2.IMREAD_GRAYSCALE), cv2.imread(annotated)


def distance_to_segment(points, segment):
    a, b = segment[:2], segment[2:]
    d = b - a
    t = np.clip(((points - a) @ d) / max(d @ d, 1e-9), 0.0, 1.0)
    return np.linalg.norm(points - (a + t[:, None] * d), axis=1)


def check_nosings(lines, nosings):
    convex = [segment for kind, segment in lines if kind == "convex"]
    used = set()
    results = []
    for start, end in nosings:
        a, b = np.array(start, float), np.array(end, float)
        samples = a + np.linspace(0.0, 1.0, max(2, int(np.linalg.norm(b - a) / 2)))[:, None] * (b - a)
        shares = [float(np.mean(distance_to_segment(samples, s) <= NEAR_PX)) for s in convex]
        touching = [i for i, share in enumerate(shares) if share >= 0.1]
        used.update(touching)
        best = max(shares) if shares else 0.0
        results.append({"whole": best >= WHOLE_SHARE, "best_share": round(best, 3),
                        "lines": len(touching)})
    return results, len(convex) - len(used)


def floor_and_person(name, meta, annotations, shape):
    depth = cv2.imread(os.path.join(FRAMES, name + "_depth.png"), cv2.IMREAD_ANYDEPTH)
    z = depth.astype(np.float64) / 1000.0
    v, u = np.mgrid[0:z.shape[0], 0:z.shape[1]]
    up = np.array(meta["up_in_optical_frame"], float)
    height = ((u - meta["cx"]) / meta["fx"] * up[0] + (v - meta["cy"]) / meta["fy"] * up[1] + up[2]) * z
    valid = z > 0
    values = height[valid]
    bins = np.arange(values.min(), values.max() + 0.02, 0.01)
    counts, edges = np.histogram(values, bins=bins)
    floor_height = float(edges[np.argmax(counts >= 0.05 * valid.sum())] + 0.005)
    person = np.zeros(shape, np.uint8)
    for polygon in annotations["person"]:
        cv2.fillPoly(person, [np.round(np.array(polygon, float)).astype(np.int32)], 1)
    floor = valid & (np.abs(height - floor_height) < FLOOR_BAND_M) & (person == 0)
    return floor, person.astype(bool), floor_height


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default=os.path.join(ROOT, "models", "stairnet_v3_demo.onnx"))
    parser.add_argument("--detect", default=os.path.join(ROOT, "build", "ws", "devel", "lib",
                                                          "stairnet_ros", "stairnet_detect"))
    parser.add_argument("--out", help="folder for the annotated check images")
    parser.add_argument("--json", help="also write the figures to this JSON file")
    args = parser.parse_args()
    meta = json.load(open(os.path.join(FRAMES, "frames.json")))
    annotations = json.load(open(os.path.join(FRAMES, "annotations.json")))
    report = {"model": os.path.relpath(args.model, ROOT)}
    with tempfile.TemporaryDirectory() as work:
        lines, mask, annotated1 = detect(args.detect, args.model, "0001", work)
        nosings, off = check_nosings(lines, annotations["0001"]["nosings"])
        whole = sum(n["whole"] for n in nosings)
        report["0001"] = {"nosings_whole": whole, "nosings": nosings, "convex_lines_off_stair": off}
        print("0001: %d of 5 nosings whole (bottom first: %s), %d convex lines off the stair" %
              (whole, " ".join("whole" if n["whole"] else "%d piece(s)/%.0f%%" %
                               (n["lines"], 100 * n["best_share"]) for n in nosings), off))
        lines0, mask0, annotated0 = detect(args.detect, args.model, "0000", work)
        floor, person, floor_height = floor_and_person("0000", meta["0000"], annotations["0000"],
                                                       mask0.shape)
        floor_tread = float(np.mean(mask0[floor] == TREAD))
        person_tread = float(np.mean(mask0[person] == TREAD))
        report["0000"] = {"floor_pixels": int(floor.sum()), "floor_as_tread": round(floor_tread, 4),
                          "person_pixels": int(person.sum()),
                          "person_as_tread": round(person_tread, 4),
                          "floor_height_m": round(floor_height, 3)}
        print("0000: floor labelled tread %.1f %% of %d px (floor %.3f m below the camera), "
              "leg and shoes labelled tread %.1f %% of %d px" %
              (100 * floor_tread, floor.sum(), -floor_height, 100 * person_tread, person.sum()))
        if args.out:
            os.makedirs(args.out, exist_ok=True)
            for start, end in annotations["0001"]["nosings"]:
                cv2.line(annotated1, tuple(map(int, start)), tuple(map(int, end)), (0, 255, 0), 1)
            cv2.imwrite(os.path.join(args.out, "0001_check.png"), annotated1)
            for region, color in ((floor, (0, 255, 255)), (person, (255, 0, 255))):
                contours, _ = cv2.findContours(region.astype(np.uint8), cv2.RETR_EXTERNAL,
                                               cv2.CHAIN_APPROX_SIMPLE)
                cv2.drawContours(annotated0, contours, -1, color, 1)
            cv2.imwrite(os.path.join(args.out, "0000_check.png"), annotated0)
    passed = whole == 5 and floor_tread <= 0.1 and person_tread <= 0.1
    report["target_met"] = passed
    print("target (5 of 5 whole, <= 10 %% floor and leg as tread): %s" % ("met" if passed else "not met"))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=1, sort_keys=True)


if __name__ == "__main__":
    main()
