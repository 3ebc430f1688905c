"""StairNetV3 loss, paper eq. 5-9.

Per line type (eq. 5, 6), averaged over the M x N grid cells (and the batch):
    alpha1 * h * (p - p*)^2 + alpha2 * (1 - h) * (p - p*)^2
    + h * (lambda_x * mean_x (x - x*)^2 + lambda_y * mean_y (y - y*)^2)
with alpha1 = 15, alpha2 = 5, h the "has line" mask, x = (x1, x2), y = (y1, y2).
Segmentation (eq. 7): BCE with logits against the one-hot class map, mean over pixels and
the 3 classes. Depth (eq. 8): psi * MSE with psi = 10. Total (eq. 9): sum of the four.

Location weights (the paper says only "adjusted after each epoch according to the
evaluation indexes"; this is our rule, see `adapt_location_weights`): both start at 10;
after every validation pass they are set proportional to the mean absolute validation
location error of each axis, keeping lambda_x + lambda_y = 20, clamped to [2, 18]. The
axis the network gets more wrong receives more of the weight.
"""

import torch.nn.functional as F

from training.labels import LINE_TYPES

ALPHA_POS = 15.0
ALPHA_NEG = 5.0
PSI = 10.0
LAMBDA_START = 10.0
LAMBDA_SUM = 20.0
LAMBDA_MIN, LAMBDA_MAX = 2.0, 18.0


def line_loss(conf, loc, conf_t, loc_t, mask, lambda_x, lambda_y):
    """Eq. 5-6 for one line type; returns (confidence term, location term)."""
    sq = (conf - conf_t) ** 2
    conf_term = (ALPHA_POS * mask * sq + ALPHA_NEG * (1 - mask) * sq).mean()
    err = (loc - loc_t) ** 2
    per_cell = (lambda_x * (err[:, 0] + err[:, 2]) / 2
                + lambda_y * (err[:, 1] + err[:, 3]) / 2)
    loc_term = (mask[:, 0] * per_cell).mean()
    return conf_term, loc_term


def stairnet_loss(outputs, batch, lambda_x=LAMBDA_START, lambda_y=LAMBDA_START):
    """`outputs` is the model's 6-tuple, `batch` a dataset batch dict.

    Returns (total, components) with components a dict of float values."""
    conf_convex, loc_convex, conf_concave, loc_concave, seg_logits, depth = outputs
    preds = {"convex": (conf_convex, loc_convex), "concave": (conf_concave, loc_concave)}
    parts = {}
    for name in LINE_TYPES:
        conf_term, loc_term = line_loss(*preds[name], batch["conf_" + name],
                                        batch["loc_" + name], batch["mask_" + name],
                                        lambda_x, lambda_y)
        parts[name + "_conf"] = conf_term
        parts[name + "_loc"] = loc_term
    onehot = F.one_hot(batch["seg"], seg_logits.shape[1]).permute(0, 3, 1, 2).to(seg_logits)
    parts["segmentation"] = F.binary_cross_entropy_with_logits(seg_logits, onehot)
    parts["depth"] = PSI * F.mse_loss(depth, batch["depth"])
    total = sum(parts.values())
    return total, {k: float(v.detach()) for k, v in parts.items()}


def adapt_location_weights(err_x, err_y):
    """New (lambda_x, lambda_y) from the validation mean absolute location errors."""
    if not (err_x + err_y > 0):
        return LAMBDA_START, LAMBDA_START
    lx = min(max(LAMBDA_SUM * err_x / (err_x + err_y), LAMBDA_MIN), LAMBDA_MAX)
    return lx, LAMBDA_SUM - lx
