"""Time training steps (forward, loss, backward, Adam) on random data.

    python3 -m training.benchmark --width 0.25 --input-size 256 --batch-size 4 --steps 3

Data loading is not included; the first step is a warm-up and is not counted.
"""

import argparse
import time

import torch

from training.labels import LINE_TYPES, grid_shape
from training.loss import stairnet_loss
from training.model import StairNetV3


def random_batch(batch_size, size, device):
    rows, cols = grid_shape(size)
    batch = {"image": torch.rand(batch_size, 3, size, size) * 2 - 1,
             "depth": torch.rand(batch_size, 1, size, size),
             "seg": torch.randint(0, 3, (batch_size, size, size))}
    for name in LINE_TYPES:
        batch["conf_" + name] = torch.rand(batch_size, 1, rows, cols)
        batch["loc_" + name] = torch.rand(batch_size, 4, rows, cols)
        batch["mask_" + name] = (torch.rand(batch_size, 1, rows, cols) < 0.05).float()
    return {k: v.to(device) for k, v in batch.items()}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--width", type=float, default=0.5)
    p.add_argument("--input-size", type=int, default=512)
    p.add_argument("--batch-size", type=int, default=4)
    p.add_argument("--steps", type=int, default=3)
    p.add_argument("--threads", type=int)
    p.add_argument("--device", default="cpu")
    args = p.parse_args(argv)
    if args.threads:
        torch.set_num_threads(args.threads)
    device = torch.device(args.device)
    torch.manual_seed(0)
    model = StairNetV3(args.width, args.input_size).to(device).train()
    optimizer = torch.optim.Adam(model.parameters(), lr=2.5e-4, weight_decay=1e-6)
    batch = random_batch(args.batch_size, args.input_size, device)
    times = []
    for step in range(args.steps + 1):
        if device.type == "cuda":
            torch.cuda.synchronize()
        start = time.perf_counter()
        loss, _ = stairnet_loss(model(batch["image"]), batch)
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        optimizer.step()
        if device.type == "cuda":
            torch.cuda.synchronize()
        if step:
            times.append(time.perf_counter() - start)
    per_step = sum(times) / len(times)
    print(f"width {args.width} input {args.input_size} batch {args.batch_size} on {device} "
          f"({torch.get_num_threads()} threads): {per_step:.2f} s/step, "
          f"{per_step / args.batch_size:.3f} s/image")


if __name__ == "__main__":
    main()
