#!/usr/bin/env python3
"""A picture grid of generated samples with their labels, for docs/synthetic_data.md.

    /usr/bin/python3 scripts/sample_grid.py --synth build/ws/devel/lib/stairnet_ros/stairnet_synth \
        --out docs/images/synth_samples.png [--style train] [--seed 11] [--count 24] [--columns 6]
        [--variant-tiles 6 --scan 150]

Runs `stairnet_synth dataset` (with --negatives-fraction 0.15 --single-step-fraction 0.05) into
a temporary folder and tiles the letter-boxed images (padding cropped): each tile shows the RGB
frame with risers tinted red, treads blue (light tint), convex lines blue and concave lines red,
and the frame's pose preset, lighting and stair material as a caption ("open": open risers,
"landing": a mid-flight landing). A last row shows flight variants, open risers and mid-flight
landings in turn, taken from the next --scan samples of the same set where the flight fills at
least a tenth of the frame with at least five lines. The PNG is palette-quantized to keep it small.
"""

import argparse
import json
import os
import subprocess
import tempfile

import cv2
import numpy as np

TILE_WIDTH = 200


def tile(data, name):
    image = cv2.imread(os.path.join(data, "images", name + ".jpg"))
    segmentation = cv2.imread(os.path.join(data, "segmentation", name + ".png"), cv2.IMREAD_GRAYSCALE)
    truth = json.load(open(os.path.join(data, "ground_truth", name + ".json")))
    pad = int(truth["letterbox"]["padding"][1] * truth["letterbox"]["scale"] + 0.5)
    tint = image.copy()
    tint[segmentation == 128] = (0, 0, 255)
    tint[segmentation == 255] = (255, 0, 0)
    out = cv2.addWeighted(image, 0.75, tint, 0.25, 0)
    with open(os.path.join(data, "labels", name + ".txt")) as f:
        for row in f:
            cls, x1, y1, x2, y2 = row.split()
            color = (255, 128, 0) if cls == "0" else (0, 0, 255)
            cv2.line(out, (round(float(x1)), round(float(y1))), (round(float(x2)), round(float(y2))),
                     color, 2, cv2.LINE_AA)
    out = out[pad:out.shape[0] - pad]
    height = round(out.shape[0] * TILE_WIDTH / out.shape[1])
    out = cv2.resize(out, (TILE_WIDTH, height), interpolation=cv2.INTER_AREA)
    scene = truth["scene"]
    caption = "%s %s %s" % (scene.get("kind", "stair") if "kind" in scene else scene.get("pose", ""),
                            scene["lighting"], scene["materials"]["stair"]["kind"])
    stair = truth["stair"]
    if stair.get("open_risers"):
        caption += " open"
    if "mid_landing_step" in stair:
        caption += " landing"
    cv2.rectangle(out, (0, height - 14), (TILE_WIDTH, height), (0, 0, 0), cv2.FILLED)
    cv2.putText(out, caption, (3, height - 4), cv2.FONT_HERSHEY_SIMPLEX, 0.33, (255, 255, 255), 1,
                cv2.LINE_AA)
    return out


def flight_variants(data, indices, wanted):
    """Names of samples with open risers and with a mid-flight landing, alternately."""
    found = {"open": [], "landing": []}
    for i in indices:
        name = "%06d" % i
        truth = json.load(open(os.path.join(data, "ground_truth", name + ".json")))
        segmentation = cv2.imread(os.path.join(data, "segmentation", name + ".png"),
                                  cv2.IMREAD_GRAYSCALE)
        if np.count_nonzero(segmentation) < 0.1 * segmentation.size or len(truth["lines"]) < 5:
            continue  # too little of the flight is in view to show the variant
        stair = truth["stair"]
        if stair.get("open_risers"):
            found["open"].append(name)
        elif "mid_landing_step" in stair:
            found["landing"].append(name)
    names = []
    for pair in zip(found["open"], found["landing"]):
        names.extend(pair)
    return names[:wanted]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--synth", default="build/ws/devel/lib/stairnet_ros/stairnet_synth")
    parser.add_argument("--out", required=True)
    parser.add_argument("--style", default="train")
    parser.add_argument("--seed", type=int, default=11)
    parser.add_argument("--count", type=int, default=24)
    parser.add_argument("--columns", type=int, default=6)
    parser.add_argument("--variant-tiles", type=int, default=6,
                        help="tiles of open risers / mid-flight landings in a last row (0: none)")
    parser.add_argument("--scan", type=int, default=150,
                        help="samples after --count searched for those tiles")
    parser.add_argument("--colors", type=int, default=192, help="palette size of the PNG")
    args = parser.parse_args()
    total = args.count + (args.scan if args.variant_tiles > 0 else 0)
    with tempfile.TemporaryDirectory() as data:
        # Sample i depends only on (seed, i): the first --count are those of a --count run.
        subprocess.run([args.synth, "dataset", "--out", data, "--count", str(total), "--seed",
                        str(args.seed), "--style", args.style, "--negatives-fraction", "0.15",
                        "--single-step-fraction", "0.05"], check=True, stdout=subprocess.DEVNULL)
        tiles = [tile(data, "%06d" % i) for i in range(args.count)]
        variants = flight_variants(data, range(args.count, total), args.variant_tiles)
        if len(variants) < args.variant_tiles:
            print("only %d flight variant tiles in %d samples" % (len(variants), args.scan))
        tiles += [tile(data, name) for name in variants]
    rows = [np.hstack(tiles[r:r + args.columns]) for r in range(0, len(tiles), args.columns)]
    grid = np.vstack([r for r in rows if r.shape[1] == rows[0].shape[1]])
    from PIL import Image  # python3-pil; only for the palette PNG
    rgb = Image.fromarray(cv2.cvtColor(grid, cv2.COLOR_BGR2RGB))
    rgb.quantize(colors=args.colors, method=Image.Quantize.MEDIANCUT).save(args.out, optimize=True)
    print("wrote %s (%dx%d, %d bytes)" % (args.out, grid.shape[1], grid.shape[0], os.path.getsize(args.out)))


if __name__ == "__main__":
    main()
