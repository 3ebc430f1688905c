"""Metrics of an exported ONNX model, run through cv2.dnn as the C++ node runs it.

    python3 -m training.evaluate --model model.onnx --data DIR [--json OUT]

The dataset images are already square: they are only resized to the model's input size
and normalized by the same code that prepares training inputs.
"""

import argparse
import json

import cv2
import onnx
from tqdm import tqdm

from training.dataset import StairDataset
from training.export import INPUT_NAME, read_metadata
from training.metrics import Metrics, format_metrics
from training.model import OUTPUT_NAMES


def model_input_size(path):
    """Input size from the metadata, else from the graph's input shape."""
    meta = read_metadata(path)
    if "stairnet.input_size" in meta:
        return int(meta["stairnet.input_size"])
    shape = onnx.load(path, load_external_data=False).graph.input[0].type.tensor_type.shape
    return int(shape.dim[2].dim_value)


def evaluate_onnx(model_path, data_dir, max_images=None, progress=True):
    size = model_input_size(model_path)
    net = cv2.dnn.readNetFromONNX(model_path)
    dataset = StairDataset(data_dir, size, flip=False, max_images=max_images)
    metrics = Metrics()
    for i in tqdm(range(len(dataset)), desc="evaluate", disable=not progress):
        item = dataset[i]
        net.setInput(item["image"].numpy()[None], INPUT_NAME)
        outputs = net.forward(list(OUTPUT_NAMES))
        metrics.update(outputs, {k: v.numpy()[None] for k, v in item.items()})
    result = metrics.result()
    result["images"] = len(dataset)
    result["input_size"] = size
    return result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", required=True, help="exported ONNX file")
    parser.add_argument("--data", required=True, help="dataset folder to evaluate on")
    parser.add_argument("--json", help="also write the metrics to this JSON file")
    parser.add_argument("--max-images", type=int)
    args = parser.parse_args(argv)
    result = evaluate_onnx(args.model, args.data, args.max_images)
    print(f"{args.model} on {args.data} ({result['images']} images, cv2.dnn "
          f"{cv2.__version__}): {format_metrics(result)}")
    print(json.dumps({k: round(v, 6) if isinstance(v, float) else v
                      for k, v in result.items()}, sort_keys=True))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1, sort_keys=True)


if __name__ == "__main__":
    main()
