"""Line labels: stair lines (pixel segments) -> per-cell confidence, location and mask.

This is the reference definition that the C++ encoder reproduces, so every step is
spelled out (and computed in float64):

* Input S x S, grid R x C with R = S/8, C = S/16; cell width cw = S/C, height ch = S/R.
* A line is (cls, x1, y1, x2, y2) in pixels of the S x S image, cls 0 convex, 1 concave.
  Endpoints are ordered left first: swap if x1 > x2, or x1 == x2 and y1 > y2.
* Every cell (r, c) is the closed rectangle [c*cw, (c+1)*cw] x [r*ch, (r+1)*ch]. The line
  is clipped to it (Liang-Barsky); pieces shorter than 1e-3 px are skipped. A segment on a
  shared cell border therefore belongs to both cells.
* loc = (px1/cw - c, py1/ch - r, px2/cw - c, py2/ch - r), piece endpoints left first.
* conf = exp(-d^2 / (2 sigma^2)), sigma = |L| / 2, d = distance from the piece's midpoint
  to the nearer endpoint of the whole line (paper eq. 1: 1 at the ends, e^-0.5 midway).
* mask = 1 on assigned cells. Two lines of the same type in one cell: the longer piece
  wins; on a tie the earlier line keeps the cell.
"""

import math

import numpy as np

LINE_TYPES = ("convex", "concave")
MIN_PIECE_PX = 1e-3


def grid_shape(input_size):
    return input_size // 8, input_size // 16


def left_first(x1, y1, x2, y2):
    if x1 > x2 or (x1 == x2 and y1 > y2):
        return x2, y2, x1, y1
    return x1, y1, x2, y2


def clip_segment(x1, y1, x2, y2, xmin, xmax, ymin, ymax):
    """Liang-Barsky clip against a closed rectangle; returns the piece or None."""
    dx, dy = x2 - x1, y2 - y1
    t0, t1 = 0.0, 1.0
    for p, q in ((-dx, x1 - xmin), (dx, xmax - x1), (-dy, y1 - ymin), (dy, ymax - y1)):
        if p == 0:
            if q < 0:
                return None
            continue
        t = q / p
        if p < 0:
            if t > t1:
                return None
            if t > t0:
                t0 = t
        else:
            if t < t0:
                return None
            if t < t1:
                t1 = t
    return x1 + t0 * dx, y1 + t0 * dy, x1 + t1 * dx, y1 + t1 * dy


def encode_lines(lines, input_size):
    """Encode `lines` (iterable of (cls, x1, y1, x2, y2)) for an S x S input.

    Returns {"convex": (conf, loc, mask), "concave": (...)} with float32 arrays of shape
    (1, R, C), (4, R, C), (1, R, C)."""
    rows, cols = grid_shape(input_size)
    cw, ch = input_size / cols, input_size / rows
    out = {}
    for cls, name in enumerate(LINE_TYPES):
        conf = np.zeros((1, rows, cols), np.float64)
        loc = np.zeros((4, rows, cols), np.float64)
        mask = np.zeros((1, rows, cols), np.float64)
        best = np.full((rows, cols), -1.0)  # length of the piece owning each cell
        for line in lines:
            if int(line[0]) != cls:
                continue
            _encode_one(left_first(*map(float, line[1:5])), cw, ch, rows, cols,
                        conf, loc, mask, best)
        out[name] = (conf.astype(np.float32), loc.astype(np.float32),
                     mask.astype(np.float32))
    return out


def _encode_one(line, cw, ch, rows, cols, conf, loc, mask, best):
    x1, y1, x2, y2 = line
    length = math.hypot(x2 - x1, y2 - y1)
    if length < MIN_PIECE_PX:
        return
    sigma = length / 2.0
    # Only cells touching the bounding box can receive a piece (closed rectangles, so
    # a point on a border also reaches the cell on the other side).
    c_lo = max(0, int(math.floor(min(x1, x2) / cw)) - 1)
    c_hi = min(cols - 1, int(math.floor(max(x1, x2) / cw)) + 1)
    r_lo = max(0, int(math.floor(min(y1, y2) / ch)) - 1)
    r_hi = min(rows - 1, int(math.floor(max(y1, y2) / ch)) + 1)
    for r in range(r_lo, r_hi + 1):
        for c in range(c_lo, c_hi + 1):
            piece = clip_segment(x1, y1, x2, y2, c * cw, (c + 1) * cw, r * ch, (r + 1) * ch)
            if piece is None:
                continue
            px1, py1, px2, py2 = left_first(*piece)
            plen = math.hypot(px2 - px1, py2 - py1)
            if plen < MIN_PIECE_PX or plen <= best[r, c]:
                continue
            mx, my = (px1 + px2) / 2.0, (py1 + py2) / 2.0
            d = min(math.hypot(mx - x1, my - y1), math.hypot(mx - x2, my - y2))
            best[r, c] = plen
            conf[0, r, c] = math.exp(-d * d / (2.0 * sigma * sigma))
            loc[:, r, c] = (px1 / cw - c, py1 / ch - r, px2 / cw - c, py2 / ch - r)
            mask[0, r, c] = 1.0


def flip_lines(lines, input_size):
    """Mirror lines horizontally (x -> S - x) and restore the left-first order."""
    flipped = []
    for cls, x1, y1, x2, y2 in lines:
        flipped.append((cls,) + left_first(input_size - x1, y1, input_size - x2, y2))
    return flipped
