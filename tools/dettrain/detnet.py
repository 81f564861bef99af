"""The demo far-range litchi detector: a small fully convolutional network with one YOLOv5 head.

Why this shape. At the far survey's 0.8-1.4 m a litchi (24-40 mm across) is 16-46 px wide in the
D435i's 1280x720 colour image, 6-18 px in the 512x288 network input (the frame scaled by 0.4, no
letterbox border). YOLOv5's smallest stride, 8, puts the centres of two touching 6-px fruits into
one cell; one head at stride 4 (128x72 cells) gives every fruit a cell of its own, and one anchor
suffices because the sizes span a factor of three only. The backbone goes down to stride 8 for
context (receptive field about 40 input px, two fruits across) and comes back to stride 4 by an
upsampled 1x1 projection added to the stride-4 features, a one-level FPN. Plain 3x3 convolutions
with batch norm (folded at export) and ReLU: about 207 M multiply-adds per frame, 46 k parameters
(widths 12, 24, 48).

The head is YOLOv5's Detect as exported: s = sigmoid(conv), centre = (2 s_xy - 0.5 + cell) *
stride, size = (2 s_wh)^2 * anchor, objectness and class score s, so the ONNX output is
[1, 9216, 6] (cx, cy, w, h in input pixels, objectness, class score), what the firmware's YOLOv5
decoder reads. The decoding is written channels first with scalar products and one constant of
the head's shape, then reshaped and transposed to rows, which OpenCV 4.6 dnn imports.
"""
import torch
from torch import nn

STRIDE = 4
ANCHOR_PX = 10.0   # box side prior in input pixels: (2 s)^2 * 10 spans 0..40 px
NO = 6             # cx, cy, w, h, objectness, one class


def conv(cin, cout, stride=1):
    return nn.Sequential(nn.Conv2d(cin, cout, 3, stride=stride, padding=1, bias=False),
                         nn.BatchNorm2d(cout), nn.ReLU(inplace=True))


class Detect(nn.Module):
    """YOLOv5 Detect for one stride and one anchor at a fixed input size; forward() gives the
    raw logits [N, 6, ny, nx] in training and the decoded rows [N, ny * nx, 6] in eval mode."""

    def __init__(self, channels, width, height):
        super().__init__()
        self.conv = nn.Conv2d(channels, NO, 1)
        self.nx, self.ny = width // STRIDE, height // STRIDE
        # The cell offsets, (cell - 0.5) * stride, as a constant of the head's own shape:
        # OpenCV 4.6 dnn does not broadcast a per-row or per-column constant.
        yv, xv = torch.meshgrid(torch.arange(self.ny), torch.arange(self.nx), indexing="ij")
        grid = torch.stack([xv.float() - 0.5, yv.float() - 0.5])[None] * STRIDE
        self.register_buffer("grid", grid)
        # Objectness starts near the share of cells that hold a fruit (about 1 in 100 in a far
        # view; sigmoid(-4) = 0.018), the kind of prior YOLOv5 sets with log(8 / cells).
        with torch.no_grad():
            self.conv.bias[4] = -4.0

    def forward(self, x):
        logits = self.conv(x)
        if self.training:
            return logits
        s = torch.sigmoid(logits)
        # (2 s - 0.5 + cell) * stride, (2 s)^2 * anchor, s; channels first, then rows.
        xy = s[:, 0:2] * (2.0 * STRIDE) + self.grid
        wh = s[:, 2:4] * s[:, 2:4] * (4.0 * ANCHOR_PX)
        y = torch.cat([xy, wh, s[:, 4:NO]], 1)
        return y.reshape(1, NO, self.ny * self.nx).permute(0, 2, 1)


class DetNet(nn.Module):
    def __init__(self, width=512, height=288, widths=(12, 24, 48)):
        super().__init__()
        a, b, c = widths
        self.s4 = nn.Sequential(conv(3, a, 2), conv(a, b, 2), conv(b, b))
        self.s8 = nn.Sequential(conv(b, c, 2), conv(c, c))
        self.lateral = nn.Conv2d(c, b, 1)
        self.upsample = nn.Upsample(scale_factor=2, mode="nearest")
        self.mix = conv(b, b)
        self.detect = Detect(b, width, height)

    def forward(self, x):
        f4 = self.s4(x)
        f8 = self.s8(f4)
        return self.detect(self.mix(f4 + self.upsample(self.lateral(f8))))


def decode_logits(logits):
    """Training-mode logits [N, 6, ny, nx] -> boxes (cx, cy, w, h in input px) and the
    objectness and class logits, each [N, ny, nx(, 4)], as the exported head decodes them."""
    n, _, ny, nx = logits.shape
    t = logits.permute(0, 2, 3, 1)
    s = torch.sigmoid(t[..., 0:4])
    yv, xv = torch.meshgrid(torch.arange(ny), torch.arange(nx), indexing="ij")
    cx = (2.0 * s[..., 0] - 0.5 + xv) * STRIDE
    cy = (2.0 * s[..., 1] - 0.5 + yv) * STRIDE
    w = (2.0 * s[..., 2]) ** 2 * ANCHOR_PX
    h = (2.0 * s[..., 3]) ** 2 * ANCHOR_PX
    return torch.stack([cx, cy, w, h], -1), t[..., 4], t[..., 5]


def parameter_count(model):
    return sum(p.numel() for p in model.parameters())
