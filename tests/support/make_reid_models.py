#!/usr/bin/python3
"""Tiny ONNX re-ID models whose embeddings are known in closed form, for cort-reid's onnx backend.

Input "images" [N, 3, H, W] (N, H and W free unless said). Written to OUTDIR:
  gap.onnx          GlobalAveragePool: output [N, 3, 1, 1], the per-channel means
  gap_matmul.onnx   GlobalAveragePool, Flatten, MatMul by M (3 x 4, below): output [N, 4]
  fixed_batch.onnx  GlobalAveragePool, Reshape to [1, 3]: takes a batch of 1 only
  flat_4x8.onnx     Flatten, MatMul by ones (96 x 2): takes W x H = 4 x 8 only, output [N, 2]
  bad_shape.onnx    Reshape to [N, 3, H*W]: a 3-D output, not an embedding
  not_a_model.onnx  text, not ONNX
Run with Debian's /usr/bin/python3 (python3-onnx). tests/unit/onnx_embedder_test.cpp has the
expected embeddings.
"""
import sys

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

M = [[1, 0, 0, 1], [0, 2, 0, 1], [0, 0, 3, 1]]


def save(path, nodes, inputs, output_shape, initializers=()):
    graph = helper.make_graph(
        nodes, "reid",
        [helper.make_tensor_value_info("images", TensorProto.FLOAT, inputs)],
        [helper.make_tensor_value_info("output", TensorProto.FLOAT, output_shape)],
        list(initializers))
    m = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 11)])
    m.ir_version = 6
    onnx.checker.check_model(m)
    onnx.save(m, path)


def shape(name, values):
    return numpy_helper.from_array(np.asarray(values, dtype=np.int64), name)


def main(out):
    free = ["N", 3, "H", "W"]
    gap = helper.make_node("GlobalAveragePool", ["images"], ["output"])
    save(f"{out}/gap.onnx", [gap], free, ["N", 3, 1, 1])

    nodes = [helper.make_node("GlobalAveragePool", ["images"], ["pooled"]),
             helper.make_node("Flatten", ["pooled"], ["flat"], axis=1),
             helper.make_node("MatMul", ["flat", "m"], ["output"])]
    save(f"{out}/gap_matmul.onnx", nodes, free, ["N", 4], [numpy_helper.from_array(np.asarray(M, np.float32), "m")])

    nodes = [helper.make_node("GlobalAveragePool", ["images"], ["pooled"]),
             helper.make_node("Reshape", ["pooled", "shape"], ["output"])]
    save(f"{out}/fixed_batch.onnx", nodes, [1, 3, "H", "W"], [1, 3], [shape("shape", [1, 3])])

    nodes = [helper.make_node("Flatten", ["images"], ["flat"], axis=1),
             helper.make_node("MatMul", ["flat", "ones"], ["output"])]
    save(f"{out}/flat_4x8.onnx", nodes, ["N", 3, 8, 4], ["N", 2],
         [numpy_helper.from_array(np.ones((96, 2), np.float32), "ones")])

    nodes = [helper.make_node("Reshape", ["images", "shape"], ["output"])]
    save(f"{out}/bad_shape.onnx", nodes, free, ["N", 3, "HW"], [shape("shape", [0, 3, -1])])

    with open(f"{out}/not_a_model.onnx", "w") as f:
        f.write("this is not an ONNX model\n")


if __name__ == "__main__":
    main(sys.argv[1])
