#!/usr/bin/python3
"""Writes the tiny ONNX models of tests/stack/signs_yolo_onnx_test.cpp (committed beside this
script; rerun it after changing a value, with Debian's python3-onnx and python3-numpy).

Each model maps any 3x32x32 input to fixed outputs: GlobalAveragePool -> a 1x1 Conv with zero
weights whose bias holds the wanted values -> Reshape. So the test knows every output value and
checks the decoder, the letterbox mapping and the per-class NMS exactly, without a trained model.

  tiny_decoded.onnx     [1, 6, 8]    Ultralytics layout (4 box + 2 class scores, 8 anchors),
                                    names in the ONNX metadata as an Ultralytics export has them
  tiny_transposed.onnx  [1, 8, 6]    the same values, anchor-major
  tiny_heads.onnx       [1, 18, 4, 4] + [1, 18, 2, 2]: head maps, 4 sides x 4 DFL bins + 2 class logits
  tiny_distances.onnx   [1, 6, 4, 4]: head map with the distances themselves (R = 1)
  tiny_unsupported.onnx a graph ending in an operator cv::dnn 4.6 does not import (NonZero)
  tiny_roi.onnx         tiny_distances.onnx with metadata auriga_roi = 0.25,0.75 (the backend
                        letterboxes only those frame rows); its class-1 logit is 4 - 40 x the
                        input's mean of channel 0, so the box is found only on a black band
  tiny_bad_roi.onnx     metadata auriga_roi = 0.8,0.2 (upside down)
"""
import os
import sys

import numpy as np
import onnx
from onnx import TensorProto, helper

HERE = os.path.dirname(os.path.abspath(__file__))


def constant_model(outputs, metadata=None, tail=None, weights=None):
    """outputs: list of (name, numpy array of the output's full shape); weights: {name: {flat
    output index: (w0, w1, w2)}} input-mean weights of some outputs (else zero)."""
    nodes = [helper.make_node("GlobalAveragePool", ["images"], ["pooled"])]
    inits = []
    graph_outputs = []
    for name, value in outputs:
        value = np.asarray(value, dtype=np.float32)
        n = int(value.size)
        w = np.zeros((n, 3), np.float32)
        for k, v in (weights or {}).get(name, {}).items():
            w[k] = v
        inits.append(helper.make_tensor(name + "_w", TensorProto.FLOAT, [n, 3, 1, 1], w.reshape(-1)))
        inits.append(helper.make_tensor(name + "_b", TensorProto.FLOAT, [n], value.reshape(-1)))
        inits.append(helper.make_tensor(name + "_shape", TensorProto.INT64, [value.ndim], list(value.shape)))
        nodes.append(helper.make_node("Conv", ["pooled", name + "_w", name + "_b"], [name + "_flat"], kernel_shape=[1, 1]))
        out = name if tail is None else name + "_pre"
        nodes.append(helper.make_node("Reshape", [name + "_flat", name + "_shape"], [out]))
        if tail is not None:
            nodes.append(helper.make_node(tail, [out], [name]))
            graph_outputs.append(helper.make_tensor_value_info(name, TensorProto.INT64, [value.ndim, "nonzero"]))
        else:
            graph_outputs.append(helper.make_tensor_value_info(name, TensorProto.FLOAT, list(value.shape)))
    graph = helper.make_graph(
        nodes, "tiny", [helper.make_tensor_value_info("images", TensorProto.FLOAT, [1, 3, 32, 32])], graph_outputs, inits)
    model = helper.make_model(graph, producer_name="make_tiny_yolo.py", opset_imports=[helper.make_opsetid("", 12)])
    model.ir_version = 7
    for k, v in (metadata or {}).items():
        model.metadata_props.add(key=k, value=v)
    onnx.checker.check_model(model)
    return model


def decoded():
    # anchor: cx, cy, w, h (input px), score class 0, score class 1
    anchors = [
        (10.0, 12.0, 4.0, 6.0, 0.9, 0.1),   # class 0, kept
        (10.5, 12.0, 4.0, 6.0, 0.8, 0.0),   # class 0, overlaps anchor 0: suppressed
        (10.0, 12.0, 4.0, 6.0, 0.2, 0.7),   # same box, class 1: kept (NMS is per class)
        (24.0, 20.0, 8.0, 4.0, 0.3, 0.6),   # class 1, kept
        (5.0, 5.0, 2.0, 2.0, 0.4, 0.3),     # below the 0.5 threshold
        (30.0, 2.0, 6.0, 6.0, 0.55, 0.0),   # class 0, crosses the input's corner: clipped
        (16.0, 16.0, 8.0, 8.0, 0.0, 0.0),
        (16.0, 16.0, 8.0, 8.0, 0.5, 0.5),   # exactly the threshold: dropped (score must exceed it)
    ]
    return np.array(anchors, np.float32)  # [8, 6]


def heads():
    nc, r = 2, 4
    lv0 = np.zeros((1, 4 * r + nc, 4, 4), np.float32)
    lv1 = np.zeros((1, 4 * r + nc, 2, 2), np.float32)
    lv0[:, 4 * r:] = -20.0
    lv1[:, 4 * r:] = -20.0

    def hot(level, y, x, sides):
        for side, b in enumerate(sides):
            level[0, side * r + b, y, x] = 30.0

    # level 0 (stride 8), cell y=1 x=2: class 1, logit 2; distances l=1 t=1 r=1 b=2 -> box (12,4)-(28,28)
    lv0[0, 4 * r + 1, 1, 2] = 2.0
    hot(lv0, 1, 2, (1, 1, 1, 2))
    # level 0, cell y=3 x=3: class 0, logit 1; flat bins -> 1.5 each side -> (16,16)-(40,40), clipped
    lv0[0, 4 * r + 0, 3, 3] = 1.0
    # level 1 (stride 16), cell y=1 x=0: class 0, logit 3; l=0 t=1 r=1 b=0 -> (8,8)-(24,24)
    lv1[0, 4 * r + 0, 1, 0] = 3.0
    hot(lv1, 1, 0, (0, 1, 1, 0))
    # level 1, cell y=0 x=1: class 0, logit 0 = score 0.5: not above the threshold
    lv1[0, 4 * r + 0, 0, 1] = 0.0
    return lv0, lv1


def distances():
    nc = 2
    lv = np.zeros((1, 4 + nc, 4, 4), np.float32)
    lv[:, 4:] = -20.0
    # cell y=2 x=1: class 1, logit 4; l=1 t=0.5 r=2 b=1.25 -> (4,16)-(28,30)
    lv[0, 5, 2, 1] = 4.0
    lv[0, 0:4, 2, 1] = (1.0, 0.5, 2.0, 1.25)
    return lv


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else HERE
    a = decoded()
    models = {
        "tiny_decoded.onnx": constant_model([("output0", a.T[None])],
                                            metadata={"names": "{0: 'stop', 1: 'parking'}", "imgsz": "[32, 32]"}),
        "tiny_transposed.onnx": constant_model([("output0", a[None])]),
        "tiny_heads.onnx": constant_model([("p3", heads()[0]), ("p4", heads()[1])]),
        "tiny_distances.onnx": constant_model([("p3", distances())]),
        "tiny_unsupported.onnx": constant_model([("output0", a.T[None])], tail="NonZero"),
        # the class-1 logit of cell y=2 x=1 (flat index of [0, 5, 2, 1] in [1, 6, 4, 4])
        "tiny_roi.onnx": constant_model([("p3", distances())], metadata={"auriga_roi": "0.25,0.75"},
                                        weights={"p3": {5 * 16 + 2 * 4 + 1: (-40.0, 0.0, 0.0)}}),
        "tiny_bad_roi.onnx": constant_model([("p3", distances())], metadata={"auriga_roi": "0.8,0.2"}),
    }
    for name, model in models.items():
        onnx.save(model, os.path.join(out, name))
        print(name, os.path.getsize(os.path.join(out, name)), "bytes")


if __name__ == "__main__":
    main()
