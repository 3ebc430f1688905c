import importlib.util
import os

import cv2
import numpy as np

from conftest import DATA, REPO
from training.labels import encode_lines

COMMITTED = os.path.join(DATA, "label_vectors.yml")


def load_script():
    path = os.path.join(REPO, "scripts", "make_label_vectors.py")
    spec = importlib.util.spec_from_file_location("make_label_vectors", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_committed_vectors_are_what_the_script_writes(tmp_path):
    fresh = str(tmp_path / "label_vectors.yml")
    load_script().build(fresh)
    with open(fresh, "rb") as a, open(COMMITTED, "rb") as b:
        assert a.read() == b.read(), "rerun scripts/make_label_vectors.py"


def test_vectors_decode_to_the_encoder_output():
    fs = cv2.FileStorage(COMMITTED, cv2.FILE_STORAGE_READ)
    n = int(fs.getNode("num_cases").real())
    assert n >= 7
    for k in range(n):
        size = int(fs.getNode(f"case_{k}_input_size").real())
        rows, cols = fs.getNode(f"case_{k}_grid").mat().ravel().tolist()
        lines = fs.getNode(f"case_{k}_lines").mat()
        assert lines.shape[1] == 5
        labels = encode_lines([tuple(map(float, r)) for r in lines], size)
        for name in ("convex", "concave"):
            conf, loc, mask = labels[name]
            np.testing.assert_array_equal(fs.getNode(f"case_{k}_conf_{name}").mat(), conf[0])
            np.testing.assert_array_equal(fs.getNode(f"case_{k}_loc_{name}").mat(),
                                          loc.reshape(4 * rows, cols))
            np.testing.assert_array_equal(fs.getNode(f"case_{k}_mask_{name}").mat(), mask[0])
