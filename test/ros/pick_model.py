#!/usr/bin/python3
"""Prints the model a rostest runs: the bundled demo model when it is there, else the tiny test
model (random weights: the graph properties hold, but it finds no stairs). Used as
<param command=...>, so it prints the bare path without a newline."""

import os
import sys

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
demo = os.path.join(root, "models", "stairnet_v3_demo.onnx")
tiny = os.path.join(root, "test", "data", "tiny_stairnet.onnx")
sys.stdout.write(demo if os.path.isfile(demo) else tiny)
