import math

import numpy as np
import pytest

from training.labels import clip_segment, encode_lines, flip_lines, grid_shape


def test_grid_follows_input_size():
    assert grid_shape(512) == (64, 32)
    assert grid_shape(256) == (32, 16)


def test_endpoint_cells_near_one_and_midpoint_cell_e_minus_half():
    # Horizontal convex line from x=0 to x=496 in row 10 of a 512 input. Its midpoint
    # x=248 is the centre of column 15 (240..256), so that cell sees d = sigma.
    conf, loc, mask = encode_lines([(0, 0, 84, 496, 84)], 512)["convex"]
    assert mask[0, 10].sum() == 31 and mask.sum() == 31
    assert conf[0, 10, 0] == pytest.approx(math.exp(-8 ** 2 / (2 * 248 ** 2)), abs=1e-6)
    assert conf[0, 10, 0] > 0.999 and conf[0, 10, 30] > 0.999
    assert conf[0, 10, 15] == pytest.approx(math.exp(-0.5), abs=1e-6)
    assert conf[0, 10].max() <= 1.0 and conf[0, 10, 1:31].min() >= math.exp(-0.5) - 1e-6


def test_location_of_known_cells_and_corner_touch():
    # y = 4 + x/4 from (0, 4) to (32, 12), S = 128 (cells 16 x 8): passes exactly
    # through the corner (16, 8) of cells (0,0), (0,1), (1,0), (1,1).
    out = encode_lines([(1, 0, 4, 32, 12)], 128)
    conf, loc, mask = out["concave"]
    assert out["convex"][2].sum() == 0
    np.testing.assert_allclose(loc[:, 0, 0], [0, 0.5, 1, 1], atol=1e-6)
    np.testing.assert_allclose(loc[:, 1, 1], [0, 0, 1, 0.5], atol=1e-6)
    # The diagonal neighbours only touch the corner point: zero-length pieces, no label.
    assert mask[0, 0, 1] == 0 and mask[0, 1, 0] == 0
    assert mask.sum() == 2
    # Both pieces have midpoints a quarter of the way from an end: d = |L|/4, sigma = |L|/2.
    np.testing.assert_allclose(conf[0, [0, 1], [0, 1]], math.exp(-1 / 8), atol=1e-6)


def test_endpoint_order_does_not_matter():
    a = encode_lines([(0, 5, 100, 120, 30)], 128)["convex"]
    b = encode_lines([(0, 120, 30, 5, 100)], 128)["convex"]
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)


def test_line_on_cell_border_labels_both_rows():
    conf, loc, mask = encode_lines([(0, 8, 16, 100, 16)], 128)["convex"]
    assert mask[0, 1].sum() == mask[0, 2].sum() == 7 and mask.sum() == 14
    np.testing.assert_allclose(loc[1, 1, 1:7], 1.0)  # bottom border of row 1
    np.testing.assert_allclose(loc[1, 2, 1:7], 0.0)  # top border of row 2


def test_same_type_longer_piece_wins_and_tie_keeps_first():
    # Both cross cell (2, 1) = [16,32]x[16,24]; the second covers it fully, the first
    # only from x=24.
    first, second = (0, 24, 20, 60, 20), (0, 0, 18, 40, 18)
    conf, loc, mask = encode_lines([first, second], 128)["convex"]
    np.testing.assert_allclose(loc[:, 2, 1], [0, 0.25, 1, 0.25], atol=1e-6)
    # Equal pieces: the earlier line keeps the cell.
    tie_a, tie_b = (0, 0, 17, 48, 17), (0, 0, 19, 48, 19)
    loc_tie = encode_lines([tie_a, tie_b], 128)["convex"][1]
    np.testing.assert_allclose(loc_tie[1, 2, 1], 1 / 8, atol=1e-6)


def test_clip_segment_rejects_outside_and_handles_parallel_edges():
    assert clip_segment(0, 0, 10, 0, 20, 30, -1, 1) is None
    assert clip_segment(0, 5, 10, 5, 0, 10, 6, 8) is None
    assert clip_segment(-5, 2, 15, 2, 0, 10, 0, 4) == (0, 2, 10, 2)


def mirror(labels):
    """Mirror encoded labels of one type: columns reversed, x -> 1 - x, endpoints swap
    unless the piece is vertical (then left-first ordering keeps the y order)."""
    conf, loc, mask = (a[..., ::-1] for a in labels)
    x1, y1, x2, y2 = 1 - loc[0], loc[1], 1 - loc[2], loc[3]
    vertical = np.isclose(loc[0], loc[2])
    out = np.stack([np.where(vertical, x1, x2), np.where(vertical, y1, y2),
                    np.where(vertical, x2, x1), np.where(vertical, y2, y1)])
    return conf, out * mask, mask


def test_flip_lines_matches_mirrored_labels():
    lines = [(0, 5.5, 100.25, 120.75, 30.5), (1, 3, 110, 125, 60), (0, 80, 20, 80, 100),
             (1, 16, 8, 48, 24), (0, 10, 10, 120, 110), (0, 10, 110, 120, 10)]
    plain, flipped = encode_lines(lines, 128), encode_lines(flip_lines(lines, 128), 128)
    for name in ("convex", "concave"):
        for want, got in zip(mirror(plain[name]), flipped[name]):
            np.testing.assert_allclose(got, want, atol=1e-6)
    for cls, x1, y1, x2, y2 in flip_lines(lines, 128):
        assert x1 < x2 or (x1 == x2 and y1 <= y2)
