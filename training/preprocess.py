"""Input normalization shared by training, export metadata and evaluation, so the network
sees exactly the same values in PyTorch and through cv2.dnn."""

import cv2
import numpy as np

COLOR_ORDER = "RGB"
SCALE = 1.0 / 255.0
MEAN = (0.5, 0.5, 0.5)
STD = (0.5, 0.5, 0.5)
CLASS_NAMES = ("background", "riser", "tread")


def resize_square(image_bgr, size, interpolation=cv2.INTER_LINEAR):
    """Resize an already-square dataset image to size x size (no-op when it fits)."""
    if image_bgr.shape[0] == size and image_bgr.shape[1] == size:
        return image_bgr
    return cv2.resize(image_bgr, (size, size), interpolation=interpolation)


def normalize_rgb(rgb):
    """uint8 RGB H x W x 3 -> float32 3 x H x W with values (v/255 - mean)/std."""
    x = rgb.astype(np.float32) * np.float32(SCALE)
    x = (x - np.asarray(MEAN, np.float32)) / np.asarray(STD, np.float32)
    return np.ascontiguousarray(x.transpose(2, 0, 1))


def to_input(image_bgr):
    """uint8 BGR image as read by OpenCV -> network input (RGB order, normalized)."""
    return normalize_rgb(cv2.cvtColor(image_bgr, cv2.COLOR_BGR2RGB))
