"""LabelMe-style annotation folders rasterised to three-class label maps.

A folder holds images and, beside each, a LabelMe JSON file: {"imagePath": "...", "imageWidth": W,
"imageHeight": H, "shapes": [{"label": "...", "points": [[x, y], ...], "shape_type": "polygon"}]}.
Points are in pixels of the image, pixel centres at integer coordinates (as in REPLAY-FORMAT.md).
Shapes are painted in file order, so a later shape covers an earlier one (a twig drawn over a
fruit stays twig); pixels no shape covers are background. Shape types: polygon (the default when
shape_type is absent or null), rectangle (two opposite corners) and circle (centre, then a point
on the circle). Every shape label must be named by the class map (label name -> class name, e.g.
"litchi=fruit,branch=twig,leaf=background"); an unmapped label or an unknown shape type is an
error naming the file and the shape, never silently background.
"""
import json
import os

import cv2
import numpy as np

from classes import CLASSES

# cv2.fillPoly takes fixed-point vertices: 4 fractional bits keep sub-pixel polygon corners.
_SHIFT = 4
_ONE = 1 << _SHIFT


class AnnotationError(Exception):
    pass


def parse_class_map(text):
    """'a=fruit,b=twig' -> {'a': 1, 'b': 2}; class names are those of CLASSES."""
    mapping = {}
    for item in text.split(","):
        item = item.strip()
        if not item:
            continue
        if "=" not in item:
            raise AnnotationError("class map: '%s' is not LABEL=CLASS" % item)
        label, cls = (s.strip() for s in item.split("=", 1))
        if cls not in CLASSES:
            raise AnnotationError("class map: '%s' maps to '%s', not one of %s" %
                                  (label, cls, ", ".join(CLASSES)))
        if label in mapping and mapping[label] != CLASSES.index(cls):
            raise AnnotationError("class map: '%s' is mapped twice" % label)
        mapping[label] = CLASSES.index(cls)
    if not mapping:
        raise AnnotationError("class map: empty")
    return mapping


def _fixed(points):
    return np.round(np.asarray(points, dtype=np.float64) * _ONE).astype(np.int32)


def _paint(labels, shape, value, where):
    kind = shape.get("shape_type") or "polygon"
    points = shape.get("points")
    if not isinstance(points, list) or not all(
            isinstance(p, list) and len(p) == 2 and all(isinstance(v, (int, float)) for v in p)
            for p in points):
        raise AnnotationError("%s: points: expected a list of [x, y] pairs" % where)
    if kind == "polygon":
        if len(points) < 3:
            raise AnnotationError("%s: a polygon needs at least 3 points, has %d" % (where, len(points)))
        cv2.fillPoly(labels, [_fixed(points)], int(value), lineType=cv2.LINE_8, shift=_SHIFT)
    elif kind == "rectangle":
        if len(points) != 2:
            raise AnnotationError("%s: a rectangle needs 2 points, has %d" % (where, len(points)))
        (x0, y0), (x1, y1) = points
        corners = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
        cv2.fillPoly(labels, [_fixed(corners)], int(value), lineType=cv2.LINE_8, shift=_SHIFT)
    elif kind == "circle":
        if len(points) != 2:
            raise AnnotationError("%s: a circle needs 2 points, has %d" % (where, len(points)))
        (cx, cy), (px, py) = points
        r = float(np.hypot(px - cx, py - cy))
        centre = tuple(int(v) for v in _fixed([cx, cy]))
        cv2.circle(labels, centre, int(round(r * _ONE)), int(value), thickness=-1,
                   lineType=cv2.LINE_8, shift=_SHIFT)
    else:
        raise AnnotationError("%s: shape_type '%s' is not polygon, rectangle or circle" % (where, kind))


def rasterise(doc, width, height, class_map, what):
    """Label map (height x width, uint8, classes of CLASSES) of one LabelMe document."""
    labels = np.zeros((height, width), np.uint8)
    shapes = doc.get("shapes")
    if not isinstance(shapes, list):
        raise AnnotationError("%s: shapes: expected a list" % what)
    for i, shape in enumerate(shapes):
        where = "%s: shapes[%d]" % (what, i)
        if not isinstance(shape, dict) or not isinstance(shape.get("label"), str):
            raise AnnotationError("%s: label: expected a string" % where)
        label = shape["label"]
        if label not in class_map:
            raise AnnotationError("%s: label '%s' is not in the class map" % (where, label))
        _paint(labels, shape, class_map[label], where)
    return labels


def read_annotation(json_path, class_map):
    """(colour RGB uint8 HxWx3, labels uint8 HxW) of one LabelMe JSON file and its image."""
    with open(json_path) as f:
        try:
            doc = json.load(f)
        except json.JSONDecodeError as e:
            raise AnnotationError("%s: not JSON: %s" % (json_path, e))
    if not isinstance(doc, dict) or not isinstance(doc.get("imagePath"), str):
        raise AnnotationError("%s: imagePath: expected a string" % json_path)
    image_path = os.path.join(os.path.dirname(json_path), doc["imagePath"])
    bgr = cv2.imread(image_path, cv2.IMREAD_COLOR)
    if bgr is None:
        raise AnnotationError("%s: imagePath: cannot read %s" % (json_path, image_path))
    h, w = bgr.shape[:2]
    for key, actual in (("imageWidth", w), ("imageHeight", h)):
        if key in doc and doc[key] != actual:
            raise AnnotationError("%s: %s is %s, the image has %d" % (json_path, key, doc[key], actual))
    return bgr[:, :, ::-1].copy(), rasterise(doc, w, h, class_map, json_path)


def annotation_files(folder):
    names = sorted(n for n in os.listdir(folder) if n.endswith(".json"))
    if not names:
        raise AnnotationError("%s: no LabelMe .json files" % folder)
    return [os.path.join(folder, n) for n in names]
