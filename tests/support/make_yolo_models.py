#!/usr/bin/python3
"""Tiny ONNX models with constant YOLO-layout outputs, for cort-detector's onnx backend tests.

Each is one Conv whose weights are zero and whose bias holds the output (so the output does not
depend on the image), reshaped to the layout. Input "images" [1, 3, 32, 32]. Written to OUTDIR:
  yolov8_const.onnx  [1, 4 + 3, 4]: per box cx, cy, w, h, then 3 class scores
  yolov5_const.onnx  [1, 2, 5 + 3]: per box cx, cy, w, h, objectness, 3 class scores
  bad_shape.onnx     [1, 7]
  classes.txt        person, car, bicycle
Run with Debian's /usr/bin/python3 (python3-onnx). The expected detections are in
tests/unit/yolo_detector_test.cpp.
"""
import sys

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

SIDE = 32


def model(path, values, shape):
    values = np.asarray(values, dtype=np.float32).reshape(-1)
    channels = values.size
    weights = numpy_helper.from_array(np.zeros((channels, 3, SIDE, SIDE), dtype=np.float32), "w")
    bias = numpy_helper.from_array(values, "b")
    target = numpy_helper.from_array(np.asarray(shape, dtype=np.int64), "shape")
    conv = helper.make_node("Conv", ["images", "w", "b"], ["conv"], kernel_shape=[SIDE, SIDE])
    reshape = helper.make_node("Reshape", ["conv", "shape"], ["output"])
    graph = helper.make_graph(
        [conv, reshape], "const_yolo",
        [helper.make_tensor_value_info("images", TensorProto.FLOAT, [1, 3, SIDE, SIDE])],
        [helper.make_tensor_value_info("output", TensorProto.FLOAT, list(shape))],
        [weights, bias, target])
    m = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 11)])
    m.ir_version = 6
    onnx.checker.check_model(m)
    onnx.save(m, path)


def main(out):
    # v8: attribute rows (cx, cy, w, h, person, car, bicycle) by box columns.
    boxes = [  # cx, cy, w, h, scores
        (16, 16, 8, 4, 0.9, 0.1, 0.0),  # person
        (17, 16, 8, 4, 0.8, 0.0, 0.0),  # person, overlaps the first: suppressed
        (16, 16, 8, 4, 0.0, 0.7, 0.0),  # car, the same box: kept (NMS is per class)
        (5, 5, 2, 2, 0.1, 0.1, 0.2),    # below the score threshold
    ]
    model(f"{out}/yolov8_const.onnx", np.asarray(boxes, dtype=np.float32).T, [1, 7, 4])
    v5 = [
        (16, 16, 8, 4, 0.5, 0.2, 0.9, 0.1),  # car at 0.5 x 0.9 = 0.45
        (8, 8, 4, 4, 0.9, 0.1, 0.1, 0.2),    # 0.18: below the threshold
    ]
    model(f"{out}/yolov5_const.onnx", v5, [1, 2, 8])
    model(f"{out}/bad_shape.onnx", np.arange(7), [1, 7])
    with open(f"{out}/classes.txt", "w") as f:
        f.write("person\ncar\nbicycle\n")


if __name__ == "__main__":
    main(sys.argv[1])
