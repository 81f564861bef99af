"""The three classes of the segmenters' label maps, named and numbered as in
algorithms/core/labels.hpp, and how a replay folder's truth labels map onto them."""
import numpy as np

CLASSES = ("background", "fruit", "twig")

# labels.png values (REPLAY-FORMAT.md) -> class index: fruit and twig stay; leaf (3), bunch (4),
# bifurcate stem (5) and anything else become background, as a three-class segmenter treats them.
_TRUTH_TO_CLASS = np.zeros(256, np.uint8)
_TRUTH_TO_CLASS[1] = 1
_TRUTH_TO_CLASS[2] = 2


def three_classes(truth_labels):
    return _TRUTH_TO_CLASS[truth_labels]
