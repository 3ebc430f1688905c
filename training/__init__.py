"""StairNetV3 training path: model, labels, dataset, loss, metrics, train / export /
evaluate command lines. See docs/training.md."""
