"""Validation metrics, accumulated over a whole data set.

Lines: a grid cell is predicted positive when its confidence is >= 0.5 and is a ground
truth positive when its mask is 1. TP / FP / FN are summed over both line types and all
images; precision = TP/(TP+FP), recall = TP/(TP+FN), IoU = TP/(TP+FP+FN).
Segmentation: PA = correct pixels / all pixels; MPA = mean over the classes present in
the ground truth of that class's recall (correct / ground-truth pixels of the class).
Also the mean absolute location error per axis on ground-truth cells (x in cell widths,
y in cell heights), which drives the loss's location weights.
"""

import numpy as np

from training.labels import LINE_TYPES

CONF_THRESHOLD = 0.5


def _np(x):
    return x.detach().cpu().numpy() if hasattr(x, "detach") else np.asarray(x)


def _ratio(num, den):
    return float(num) / den if den else 0.0


class Metrics:
    def __init__(self, num_classes=3, threshold=CONF_THRESHOLD):
        self.num_classes = num_classes
        self.threshold = threshold
        self.tp = self.fp = self.fn = 0
        self.confusion = np.zeros((num_classes, num_classes), np.int64)  # [gt, pred]
        self.loc_abs = np.zeros(2)   # summed |error| for x, y
        self.loc_count = 0           # number of x (= y) coordinates summed

    def update(self, outputs, batch):
        """`outputs`: the model's 6 outputs (torch or numpy, batched); `batch`: the
        dataset batch dict (conf_*/loc_*/mask_* and seg)."""
        conf_convex, loc_convex, conf_concave, loc_concave, seg_logits = outputs[:5]
        preds = {"convex": (conf_convex, loc_convex), "concave": (conf_concave, loc_concave)}
        for name in LINE_TYPES:
            conf, loc = _np(preds[name][0]), _np(preds[name][1])
            gt = _np(batch["mask_" + name]) > 0.5
            pred = conf >= self.threshold
            self.tp += int(np.sum(pred & gt))
            self.fp += int(np.sum(pred & ~gt))
            self.fn += int(np.sum(~pred & gt))
            err = np.abs(loc - _np(batch["loc_" + name]))
            cells = gt[:, 0]
            self.loc_abs += [err[:, 0][cells].sum() + err[:, 2][cells].sum(),
                             err[:, 1][cells].sum() + err[:, 3][cells].sum()]
            self.loc_count += 2 * int(cells.sum())
        pred_cls = _np(seg_logits).argmax(1).ravel()
        gt_cls = _np(batch["seg"]).ravel().astype(np.int64)
        k = self.num_classes
        self.confusion += np.bincount(gt_cls * k + pred_cls, minlength=k * k).reshape(k, k)

    def result(self):
        c = self.confusion
        present = c.sum(1) > 0
        recalls = np.diag(c)[present] / c.sum(1)[present]
        return {
            "precision": _ratio(self.tp, self.tp + self.fp),
            "recall": _ratio(self.tp, self.tp + self.fn),
            "iou": _ratio(self.tp, self.tp + self.fp + self.fn),
            "pa": _ratio(np.trace(c), c.sum()),
            "mpa": float(recalls.mean()) if recalls.size else 0.0,
            "loc_err_x": _ratio(self.loc_abs[0], self.loc_count),
            "loc_err_y": _ratio(self.loc_abs[1], self.loc_count),
        }


def format_metrics(m):
    return (f"P {100 * m['precision']:.1f}  R {100 * m['recall']:.1f}  "
            f"IoU {100 * m['iou']:.1f}  PA {100 * m['pa']:.1f}  MPA {100 * m['mpa']:.1f}")
