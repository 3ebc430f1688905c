"""Train StairNetV3 on the RGB-D stair dataset layout.

    python3 -m training.train --data DIR [--val DIR] --width 0.5 --input-size 512 \
        --epochs N --device cuda --out runs/NAME [--resume runs/NAME/last.pt]

Defaults follow the paper: Adam, lr 2.5e-4 halved every 50 epochs, weight decay 1e-6,
batch 4, random horizontal flip p = 0.5. After every epoch the validation set gives line
precision / recall / IoU at confidence 0.5 and segmentation PA / MPA; the location loss
weights are re-derived from the validation location error (see training.loss). Writes
last.pt every epoch, best.pt at the best validation line IoU, history.json and curves.png.
"""

import argparse
import json
import os
import random
import time

import numpy as np
import torch
from torch.utils.data import DataLoader
from tqdm import tqdm

from training.dataset import StairDataset, list_samples
from training.loss import LAMBDA_START, adapt_location_weights, stairnet_loss
from training.metrics import Metrics, format_metrics
from training.model import PRESETS, StairNetV3, count_parameters


def parse_width(text):
    return PRESETS[text] if text in PRESETS else float(text)


def parse_args(argv=None):
    p = argparse.ArgumentParser(description="Train StairNetV3.")
    p.add_argument("--data", required=True, help="training set folder (images/, depthes/, "
                   "segmentation/, labels/)")
    p.add_argument("--val", help="validation set folder; default: split --data")
    p.add_argument("--val-fraction", type=float, default=0.1,
                   help="share of --data held out for validation when --val is not given")
    p.add_argument("--width", type=parse_width, default=0.5,
                   help="width factor or preset (large=1.0, medium=0.75, small=0.5)")
    p.add_argument("--input-size", type=int, default=512, help="square input size S")
    p.add_argument("--epochs", type=int, default=150)
    p.add_argument("--batch-size", type=int, default=4)
    p.add_argument("--lr", type=float, default=2.5e-4)
    p.add_argument("--lr-step", type=int, default=50, help="halve the lr every N epochs")
    p.add_argument("--weight-decay", type=float, default=1e-6)
    p.add_argument("--device", default="cuda" if torch.cuda.is_available() else "cpu")
    p.add_argument("--out", default="runs/stairnet", help="output folder")
    p.add_argument("--resume", help="checkpoint to continue from (e.g. OUT/last.pt)")
    p.add_argument("--init", help="fine-tune: start from this checkpoint's weights and location "
                   "weights, with a fresh optimizer, lr schedule, epoch count and best IoU")
    p.add_argument("--max-train-images", type=int, help="use only the first N training images")
    p.add_argument("--max-val-images", type=int, help="use only the first N validation images")
    p.add_argument("--threads", type=int, help="torch CPU threads")
    p.add_argument("--workers", type=int, default=2, help="data loader processes")
    p.add_argument("--seed", type=int, default=0)
    return p.parse_args(argv)


def seed_everything(seed):
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)


def build_datasets(args):
    if args.val:
        train_names, val_root, val_names = None, args.val, None
    else:
        names = list_samples(args.data)
        if len(names) < 2:
            raise SystemExit(f"{args.data}: need at least 2 samples to split off validation")
        random.Random(args.seed).shuffle(names)
        n_val = max(1, int(round(len(names) * args.val_fraction)))
        val_names, train_names, val_root = sorted(names[:n_val]), sorted(names[n_val:]), args.data
    train = StairDataset(args.data, args.input_size, flip=True, names=train_names,
                         max_images=args.max_train_images)
    val = StairDataset(val_root, args.input_size, flip=False, names=val_names,
                       max_images=args.max_val_images)
    return train, val


def to_device(batch, device):
    return {k: v.to(device, non_blocking=True) for k, v in batch.items()}


def evaluate(model, loader, device, lambdas):
    """Validation loss and metrics of `model` over `loader`."""
    model.eval()
    metrics, total, count = Metrics(), 0.0, 0
    with torch.no_grad():
        for batch in loader:
            batch = to_device(batch, device)
            outputs = model(batch["image"])
            loss, _ = stairnet_loss(outputs, batch, *lambdas)
            total += float(loss) * len(batch["image"])
            count += len(batch["image"])
            metrics.update(outputs, batch)
    result = metrics.result()
    result["loss"] = total / max(count, 1)
    return result


def plot_history(history, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    epochs = [h["epoch"] for h in history]
    fig, (ax_loss, ax_metric) = plt.subplots(1, 2, figsize=(11, 4))
    ax_loss.plot(epochs, [h["train_loss"] for h in history], label="train")
    ax_loss.plot(epochs, [h["val"]["loss"] for h in history], label="validation")
    ax_loss.set_xlabel("epoch")
    ax_loss.set_ylabel("loss")
    ax_loss.set_yscale("log")
    ax_loss.legend()
    for key, label in (("precision", "line P"), ("recall", "line R"), ("iou", "line IoU"),
                       ("pa", "seg PA"), ("mpa", "seg MPA")):
        ax_metric.plot(epochs, [100 * h["val"][key] for h in history], label=label)
    ax_metric.set_xlabel("epoch")
    ax_metric.set_ylabel("%")
    ax_metric.set_ylim(0, 100)
    ax_metric.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None):
    args = parse_args(argv)
    if args.threads:
        torch.set_num_threads(args.threads)
    seed_everything(args.seed)
    device = torch.device(args.device)
    os.makedirs(args.out, exist_ok=True)

    train_set, val_set = build_datasets(args)
    if len(train_set) < 2:
        raise SystemExit("need at least 2 training images (BatchNorm on pooled features)")
    batch_size = min(args.batch_size, len(train_set))
    # drop_last: a last batch of one would break BatchNorm on the pooled SK features.
    train_loader = DataLoader(train_set, batch_size, shuffle=True, drop_last=True,
                              num_workers=args.workers, pin_memory=device.type == "cuda",
                              persistent_workers=args.workers > 0)
    val_loader = DataLoader(val_set, batch_size, shuffle=False, num_workers=args.workers,
                            pin_memory=device.type == "cuda")

    start_epoch, history, best_iou = 0, [], -1.0
    lambdas = (LAMBDA_START, LAMBDA_START)
    if args.resume and args.init:
        raise SystemExit("train: give --resume or --init, not both")
    resume = torch.load(args.resume, map_location="cpu") if args.resume else None
    init = torch.load(args.init, map_location="cpu") if args.init else None
    if resume or init:
        args.width, args.input_size = (resume or init)["width"], (resume or init)["input_size"]
    model = StairNetV3(args.width, args.input_size).to(device)
    optimizer = torch.optim.Adam(model.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    scheduler = torch.optim.lr_scheduler.StepLR(optimizer, args.lr_step, gamma=0.5)
    if resume:
        model.load_state_dict(resume["model"])
        optimizer.load_state_dict(resume["optimizer"])
        scheduler.load_state_dict(resume["scheduler"])
        start_epoch, history = resume["epoch"], resume["history"]
        best_iou, lambdas = resume["best_iou"], tuple(resume["lambdas"])
        print(f"resumed {args.resume} after epoch {start_epoch}")
    if init:
        # The weights and the loss's location weights carry over; the schedule restarts, and
        # best.pt is chosen on this run's validation set only.
        model.load_state_dict(init["model"])
        lambdas = tuple(init["lambdas"])
        print(f"fine-tuning from {args.init} (trained {init['epoch']} epochs on "
              f"{init.get('training_data', 'unknown data')})")
    print(f"StairNetV3 width {args.width} input {args.input_size}: "
          f"{count_parameters(model) / 1e6:.2f} M parameters; {len(train_set)} training, "
          f"{len(val_set)} validation images; device {device}")
    training_data = f"{args.data} ({len(train_set)} images)"

    for epoch in range(start_epoch, args.epochs):
        model.train()
        running, steps, started = 0.0, 0, time.time()
        bar = tqdm(train_loader, desc=f"epoch {epoch + 1}/{args.epochs}", dynamic_ncols=True)
        for batch in bar:
            batch = to_device(batch, device)
            loss, _ = stairnet_loss(model(batch["image"]), batch, *lambdas)
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            optimizer.step()
            running += float(loss)
            steps += 1
            bar.set_postfix(loss=f"{running / steps:.4f}", lr=f"{scheduler.get_last_lr()[0]:.2e}")
        scheduler.step()

        val = evaluate(model, val_loader, device, lambdas)
        lambdas = adapt_location_weights(val["loc_err_x"], val["loc_err_y"])
        history.append({"epoch": epoch + 1, "train_loss": running / max(steps, 1), "val": val,
                        "lambdas": list(lambdas), "seconds": time.time() - started})
        print(f"epoch {epoch + 1}: train loss {running / max(steps, 1):.4f}  "
              f"val loss {val['loss']:.4f}  {format_metrics(val)}  "
              f"lambda_x {lambdas[0]:.2f} lambda_y {lambdas[1]:.2f}")

        improved = val["iou"] > best_iou
        best_iou = max(best_iou, val["iou"])
        ckpt = {"model": model.state_dict(), "optimizer": optimizer.state_dict(),
                "scheduler": scheduler.state_dict(), "epoch": epoch + 1,
                "width": args.width, "input_size": args.input_size, "lambdas": list(lambdas),
                "history": history, "best_iou": best_iou, "training_data": training_data,
                "metrics": {k: val[k] for k in ("precision", "recall", "iou", "pa", "mpa")}}
        torch.save(ckpt, os.path.join(args.out, "last.pt"))
        if improved:
            torch.save(ckpt, os.path.join(args.out, "best.pt"))
            print(f"  new best line IoU {100 * best_iou:.1f} -> {args.out}/best.pt")
        with open(os.path.join(args.out, "history.json"), "w") as f:
            json.dump(history, f, indent=1)
        plot_history(history, os.path.join(args.out, "curves.png"))


if __name__ == "__main__":
    main()
