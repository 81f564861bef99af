"""A light U-Net of depthwise-separable convolutions for background / fruit / twig.

Every block is depthwise 3x3 -> batch norm -> ReLU -> pointwise 1x1 -> batch norm -> ReLU
(MobileNet's separable convolution), so the network stays far under a million parameters and
cheap per pixel. The encoder halves the resolution four times; the decoder upsamples (nearest,
x2), concatenates the encoder's map of that size and mixes it with a separable block, ending at
the input resolution, where thin twigs are still a pixel or two wide. Only operators OpenCV 4.6
dnn imports from ONNX (Conv with groups, BatchNormalization folded at export, Relu, Resize
nearest, Concat) are used.
"""
import torch
from torch import nn


def separable(cin, cout, stride=1, dilation=1):
    return nn.Sequential(
        nn.Conv2d(cin, cin, 3, stride=stride, padding=dilation, dilation=dilation, groups=cin, bias=False),
        nn.BatchNorm2d(cin), nn.ReLU(inplace=True),
        nn.Conv2d(cin, cout, 1, bias=False), nn.BatchNorm2d(cout), nn.ReLU(inplace=True))


class SegNet(nn.Module):
    def __init__(self, classes=3, widths=(16, 32, 48, 64, 96)):
        super().__init__()
        w = widths
        self.stem = nn.Sequential(nn.Conv2d(3, w[0], 3, padding=1, bias=False),
                                  nn.BatchNorm2d(w[0]), nn.ReLU(inplace=True))
        self.down = nn.ModuleList()
        for i in range(1, len(w)):
            self.down.append(nn.Sequential(separable(w[i - 1], w[i], stride=2), separable(w[i], w[i])))
        # Context at 1/16: two dilated blocks widen the receptive field without more downsampling.
        self.context = nn.Sequential(separable(w[-1], w[-1], dilation=2), separable(w[-1], w[-1], dilation=4))
        self.up = nn.ModuleList()
        for i in range(len(w) - 1, 0, -1):
            self.up.append(separable(w[i] + w[i - 1], w[i - 1]))
        self.head = nn.Conv2d(w[0], classes, 1)
        self.upsample = nn.Upsample(scale_factor=2, mode="nearest")

    def forward(self, x):
        skips = [self.stem(x)]
        for block in self.down:
            skips.append(block(skips[-1]))
        y = self.context(skips.pop())
        for block in self.up:
            y = block(torch.cat([self.upsample(y), skips.pop()], 1))
        return self.head(y)


def parameter_count(model):
    return sum(p.numel() for p in model.parameters())


def export_onnx(model, width, height, path, opset=11, output_name="logits"):
    """Writes the model (eval mode, batch norm folded into the convolutions) as ONNX for OpenCV
    dnn: input "input" [1, 3, height, width], output `output_name` (the segmenter's "logits"
    [1, classes, height, width]; tools/dettrain exports its detector through it too)."""
    import io
    import onnx
    model = model.eval().to(memory_format=torch.contiguous_format)
    buf = io.BytesIO()
    torch.onnx.export(model, torch.zeros(1, 3, height, width), buf, opset_version=opset,
                      input_names=["input"], output_names=[output_name], do_constant_folding=True)
    proto = onnx.load_from_string(buf.getvalue())
    _inline_identity_initializers(proto.graph)
    onnx.checker.check_model(proto)
    with open(path, "wb") as f:
        f.write(proto.SerializeToString())


def _inline_identity_initializers(graph):
    # The exporter shares equal folded tensors (e.g. zero biases) through Identity nodes, which
    # OpenCV 4.6 dnn cannot import: give each such output its own copy of the tensor.
    import onnx
    inits = {t.name: t for t in graph.initializer}
    keep = []
    for node in graph.node:
        if node.op_type == "Identity" and node.input[0] in inits:
            copy = onnx.TensorProto()
            copy.CopyFrom(inits[node.input[0]])
            copy.name = node.output[0]
            graph.initializer.append(copy)
        else:
            keep.append(node)
    del graph.node[:]
    graph.node.extend(keep)
