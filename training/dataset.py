"""Reader for the public RGB-D stair dataset layout (and our synthetic copy of it):

    DIR/images/NAME.jpg         RGB photo (read with OpenCV, so BGR in memory)
    DIR/depthes/NAME.png        8-bit normalized depth, target = value / 255
    DIR/segmentation/NAME.png   gray 0 / 128 / 255 = background / riser / tread
    DIR/labels/NAME.txt         one stair line per row: cls x1 y1 x2 y2 (cls 0 convex,
                                1 concave; pixels of the image)

Images are normally 512 x 512 already; anything else is resized to the model input size
and the line coordinates are scaled with it. Line labels are encoded once per image and
orientation (plain and mirrored) when the dataset is built, not in every epoch.
"""

import os
import random

import cv2
import numpy as np
import torch
from torch.utils.data import Dataset

from training.labels import LINE_TYPES, encode_lines, flip_lines
from training.preprocess import resize_square, to_input

SUBDIRS = {"image": ("images", ".jpg"), "depth": ("depthes", ".png"),
           "seg": ("segmentation", ".png"), "label": ("labels", ".txt")}
DEFAULT_PALETTE = (0, 128, 255)


class DatasetError(Exception):
    """A missing, unreadable or inconsistent dataset file (the message names it)."""


def list_samples(root):
    """Sorted sample names in `root`; every name must have all four files."""
    names = {}
    for kind, (sub, ext) in SUBDIRS.items():
        folder = os.path.join(root, sub)
        if not os.path.isdir(folder):
            raise DatasetError(f"missing folder {folder}")
        names[kind] = {f[:-len(ext)] for f in os.listdir(folder) if f.endswith(ext)}
    images = names["image"]
    if not images:
        raise DatasetError(f"no *.jpg images in {os.path.join(root, 'images')}")
    for kind, (sub, ext) in SUBDIRS.items():
        missing = sorted(images - names[kind])
        if missing:
            raise DatasetError(f"missing file {os.path.join(root, sub, missing[0] + ext)} "
                               f"({len(missing)} {sub} file(s) missing)")
        orphans = sorted(names[kind] - images)
        if orphans:
            raise DatasetError(f"file {os.path.join(root, sub, orphans[0] + ext)} has no "
                               f"matching image images/{orphans[0]}.jpg")
    return sorted(images)


def read_lines(path):
    """Parse a label file into a list of (cls, x1, y1, x2, y2) tuples."""
    lines = []
    with open(path) as f:
        for number, text in enumerate(f, 1):
            fields = text.split()
            if not fields:
                continue
            try:
                if len(fields) != 5:
                    raise ValueError
                cls = int(float(fields[0]))
                coords = [float(v) for v in fields[1:]]
            except ValueError:
                raise DatasetError(f"{path}:{number}: expected 'cls x1 y1 x2 y2', "
                                   f"got {text.strip()!r}") from None
            if cls not in (0, 1):
                raise DatasetError(f"{path}:{number}: class must be 0 or 1, got {cls}")
            lines.append((cls, *coords))
    return lines


def read_image(path, flags):
    image = cv2.imread(path, flags)
    if image is None:
        raise DatasetError(f"cannot read {path}")
    return image


def gray_to_classes(gray, palette):
    """Map gray values to class indices, each pixel to the nearest palette entry (so
    slightly off values from resampling or compression still land in a class)."""
    levels = np.asarray(palette, np.int16)
    return np.abs(gray.astype(np.int16)[..., None] - levels).argmin(-1).astype(np.int64)


class StairDataset(Dataset):
    """Items are dicts of tensors: image (3,S,S), depth (1,S,S), seg (S,S) int64 and, per
    line type T, conf_T (1,R,C), loc_T (4,R,C), mask_T (1,R,C)."""

    def __init__(self, root, input_size=512, flip=False, palette=DEFAULT_PALETTE,
                 names=None, max_images=None):
        self.root = root
        self.input_size = int(input_size)
        self.flip = flip
        self.palette = tuple(palette)
        self.names = list(names) if names is not None else list_samples(root)
        if max_images:
            self.names = self.names[:max_images]
        self.labels = [self._encode(name) for name in self.names]

    def path(self, kind, name):
        sub, ext = SUBDIRS[kind]
        return os.path.join(self.root, sub, name + ext)

    def _encode(self, name):
        """Labels for the plain and the mirrored sample, computed once."""
        image_path = self.path("image", name)
        height, width = read_image(image_path, cv2.IMREAD_GRAYSCALE).shape
        sx, sy = self.input_size / width, self.input_size / height
        lines = [(c, x1 * sx, y1 * sy, x2 * sx, y2 * sy)
                 for c, x1, y1, x2, y2 in read_lines(self.path("label", name))]
        plain = encode_lines(lines, self.input_size)
        mirrored = encode_lines(flip_lines(lines, self.input_size), self.input_size)
        return plain, mirrored, (height, width)

    def __len__(self):
        return len(self.names)

    def load(self, index):
        """Resized image (BGR uint8), depth (float32 0..1) and class map of one sample."""
        name = self.names[index]
        size = self.labels[index][2]
        image = read_image(self.path("image", name), cv2.IMREAD_COLOR)
        depth = read_image(self.path("depth", name), cv2.IMREAD_GRAYSCALE)
        seg = read_image(self.path("seg", name), cv2.IMREAD_GRAYSCALE)
        for kind, array in (("depth", depth), ("seg", seg)):
            if array.shape[:2] != size:
                raise DatasetError(f"{self.path(kind, name)} is {array.shape[1]}x"
                                   f"{array.shape[0]}, its image is {size[1]}x{size[0]}")
        s = self.input_size
        image = resize_square(image, s, cv2.INTER_AREA if size[0] > s else cv2.INTER_LINEAR)
        depth = resize_square(depth, s).astype(np.float32) / 255.0
        seg = gray_to_classes(resize_square(seg, s, cv2.INTER_NEAREST), self.palette)
        return image, depth, seg

    def __getitem__(self, index):
        image, depth, seg = self.load(index)
        mirrored = self.flip and random.random() < 0.5
        if mirrored:
            image, depth, seg = image[:, ::-1], depth[:, ::-1], seg[:, ::-1]
        item = {"image": torch.from_numpy(to_input(image)),
                "depth": torch.from_numpy(np.ascontiguousarray(depth)[None]),
                "seg": torch.from_numpy(np.ascontiguousarray(seg))}
        for name in LINE_TYPES:
            conf, loc, mask = self.labels[index][1 if mirrored else 0][name]
            item["conf_" + name] = torch.from_numpy(conf)
            item["loc_" + name] = torch.from_numpy(loc)
            item["mask_" + name] = torch.from_numpy(mask)
        return item
