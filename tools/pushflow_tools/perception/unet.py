"""The networks of zebrapose and cnn_detector: a small residual U-Net for CPU inference with OpenCV 4.6 DNN.

RGB in (pixel / 255), maps at a quarter of the input resolution out. zebrapose: 256 x 256 in, 1 + B logit maps of
64 x 64 out (the object mask, then the code bits, most significant first). cnn_detector: the letterboxed frame in,
a centre heatmap with box offset and size out. Only the layers OpenCV's CPU backend runs fast are used: plain 3x3
and 1x1 convolutions with BatchNorm and ReLU (fused at import), additions, concatenations and nearest 2x upsampling.
"""
import torch
from torch import nn


def conv_bn_relu(c_in, c_out, stride=1, kernel=3):
    return nn.Sequential(
        nn.Conv2d(c_in, c_out, kernel, stride=stride, padding=kernel // 2, bias=False),
        nn.BatchNorm2d(c_out),
        nn.ReLU(inplace=True),
    )


class ResidualBlock(nn.Module):
    """Two 3x3 convolutions with an identity shortcut (ResNet's basic block)."""

    def __init__(self, channels):
        super().__init__()
        self.conv1 = conv_bn_relu(channels, channels)
        self.conv2 = nn.Sequential(nn.Conv2d(channels, channels, 3, padding=1, bias=False), nn.BatchNorm2d(channels))
        self.relu = nn.ReLU(inplace=True)

    def forward(self, x):
        return self.relu(x + self.conv2(self.conv1(x)))


class Down(nn.Sequential):
    """Halves the resolution with a strided 3x3 convolution, then one residual block."""

    def __init__(self, c_in, c_out):
        super().__init__(conv_bn_relu(c_in, c_out, stride=2), ResidualBlock(c_out))


class Up(nn.Module):
    """Nearest 2x upsampling (scale_factor, not size: OpenCV's importer needs static shapes), concatenation with the
    encoder's skip, one 3x3 convolution."""

    def __init__(self, c_in, c_skip, c_out):
        super().__init__()
        self.fuse = conv_bn_relu(c_in + c_skip, c_out)

    def forward(self, x, skip):
        x = nn.functional.interpolate(x, scale_factor=2.0, mode="nearest")
        return self.fuse(torch.cat([x, skip], dim=1))


class UNet(nn.Module):
    """widths = (w0, w1, w2, w3): channels at 1/2, 1/4 (the output grid), 1/8 and 1/16 (and 1/32) of the input,
    whose sides must be multiples of 32."""

    def __init__(self, widths, out_channels):
        super().__init__()
        w0, w1, w2, w3 = widths
        self.widths = tuple(widths)
        self.stem = conv_bn_relu(3, w0, stride=2)  # 128
        self.down1 = Down(w0, w1)  # 64
        self.down2 = Down(w1, w2)  # 32
        self.down3 = Down(w2, w3)  # 16
        self.down4 = Down(w3, w3)  # 8
        self.up3 = Up(w3, w3, w2)  # 16
        self.up2 = Up(w2, w2, w1)  # 32
        self.up1 = Up(w1, w1, w1)  # 64
        self.refine = conv_bn_relu(w1, w1)
        self.head = nn.Conv2d(w1, out_channels, 1)

    def forward(self, x):
        s64 = self.down1(self.stem(x))
        s32 = self.down2(s64)
        s16 = self.down3(s32)
        y = self.down4(s16)
        y = self.up3(y, s16)
        y = self.up2(y, s32)
        y = self.up1(y, s64)
        return self.head(self.refine(y))


def count_macs(model, input_height, input_width):
    """Multiply-accumulates of one forward pass (convolutions only; the rest is negligible)."""
    macs = 0

    def hook(module, inputs, output):
        nonlocal macs
        k = module.kernel_size[0] * module.kernel_size[1] * module.in_channels // module.groups
        macs += output.numel() * k

    handles = [m.register_forward_hook(hook) for m in model.modules() if isinstance(m, nn.Conv2d)]
    with torch.no_grad():
        model.eval()
        model(torch.zeros(1, 3, input_height, input_width))
    for h in handles:
        h.remove()
    return macs
