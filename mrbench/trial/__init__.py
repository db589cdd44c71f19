"""One trial: the curriculum's stages, the training loop, evaluations and their metrics."""
