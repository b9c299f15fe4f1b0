#!/usr/bin/python3
"""A network with the export path of the Ultralytics YOLOv8 Detect head (per-stride Concat of the
box (4 x 16 DFL bins) and class branches, then DFL softmax + 1x1 conv, dist2bbox with a chunk of
the 3-D distance tensor, strides, sigmoid), random weights, exported like a stock export
(PyTorch, opset 12, static 320x320): for the test that OpenCV 4.6 refuses the in-graph decode and
loads the same graph cut at its head maps (scripts/cut-yolo-heads).

    make_yolov8_like.py OUT.onnx
"""
import sys

import torch
import torch.nn as nn


class DFL(nn.Module):
    def __init__(self, c1=16):
        super().__init__()
        self.conv = nn.Conv2d(c1, 1, 1, bias=False).requires_grad_(False)
        self.conv.weight.data[:] = torch.arange(c1, dtype=torch.float).view(1, c1, 1, 1)
        self.c1 = c1
    def forward(self, x):
        b, c, a = x.shape
        return self.conv(x.view(b, 4, self.c1, a).transpose(2, 1).softmax(1)).view(b, 4, a)



class Net(nn.Module):
    def __init__(self, nc=12, reg=16):
        super().__init__()
        self.nc, self.reg = nc, reg
        self.b = nn.Sequential(nn.Conv2d(3, 16, 3, 2, 1), nn.SiLU(), nn.Conv2d(16, 16, 3, 2, 1), nn.SiLU(), nn.Conv2d(16, 16, 3, 2, 1), nn.SiLU())
        self.b2 = nn.Sequential(nn.Conv2d(16, 16, 3, 2, 1), nn.SiLU())
        self.cv2 = nn.ModuleList([nn.Conv2d(16, 4 * reg, 1), nn.Conv2d(16, 4 * reg, 1)])
        self.cv3 = nn.ModuleList([nn.Conv2d(16, nc, 1), nn.Conv2d(16, nc, 1)])
        self.dfl = DFL(reg)
    def forward(self, im):
        p3 = self.b(im); p4 = self.b2(p3); x = [p3, p4]
        for i in range(2):
            x[i] = torch.cat((self.cv2[i](x[i]), self.cv3[i](x[i])), 1)
        shape = x[0].shape
        # anchors as constants (Ultralytics make_anchors at export)
        anchors, strides = [], []
        for xi, s in zip(x, (8, 16)):
            h, w = xi.shape[2:]
            sy, sx = torch.meshgrid(torch.arange(h) + 0.5, torch.arange(w) + 0.5, indexing="ij")
            anchors.append(torch.stack((sx, sy), -1).view(-1, 2)); strides.append(torch.full((h * w, 1), float(s)))
        anchors = torch.cat(anchors).transpose(0, 1)[None]; strides = torch.cat(strides).transpose(0, 1)
        x_cat = torch.cat([xi.view(shape[0], 4 * self.reg + self.nc, -1) for xi in x], 2)
        box, cls = x_cat.split((self.reg * 4, self.nc), 1)
        d = self.dfl(box)
        lt, rb = d.chunk(2, 1)
        x1y1 = anchors - lt; x2y2 = anchors + rb
        dbox = torch.cat(((x1y1 + x2y2) / 2, x2y2 - x1y1), 1) * strides
        return torch.cat((dbox, cls.sigmoid()), 1)


torch.manual_seed(0)
m = Net().eval()
torch.onnx.export(m, torch.zeros(1, 3, 320, 320), sys.argv[1], opset_version=12, input_names=["images"], output_names=["output0"])
open(sys.argv[1][:-5] + ".yaml", "w").write("names: [" + ",".join(f"c{i}" for i in range(12)) + "]\n")
