"""The 1D convolutional strand codec (appendix D, "The 1D convolution encoder and decoder").

A sequence of P 3-vectors (the 16-point low-pass curve, or the 32 curl DCT coefficients) is
halved by resolution blocks down to length 4 (16 -> 8 -> 4, or 32 -> 16 -> 8 -> 4), flattened to
4 C numbers and mapped by two linear layers to a code. The decoder mirrors it, doubling the length
by depth-to-space. Both work on any leading shape (..., P, 3) <-> (..., code).
"""
from __future__ import annotations

import math

import torch
from torch import nn

from tress.models.layers import GROUPS, MLP, resolution_stack

BOTTOM = 4  # the sequence length where the codec flattens


def _levels(length: int) -> int:
    levels = round(math.log2(length / BOTTOM))
    if length != BOTTOM * 2 ** levels or levels < 1:
        raise ValueError(f"Expected a sequence length of 4 * 2^k (k >= 1), got {length}")
    return levels


def _check_widths(channels: int, code: int) -> None:
    if channels % GROUPS or code % GROUPS:
        raise ValueError(f"channels and code must be multiples of {GROUPS}")


class StrandEncoder(nn.Module):
    """(..., P, 3) -> (..., code)."""

    def __init__(self, length: int, channels: int, code: int) -> None:
        super().__init__()
        _check_widths(channels, code)
        self.length = length
        self.convs = resolution_stack(1, 3, [channels] * _levels(length), "down")
        self.mlp = MLP([channels * BOTTOM, code, code])

    def forward(self, curves: torch.Tensor) -> torch.Tensor:
        lead = curves.shape[:-2]
        x = curves.reshape(-1, self.length, 3).transpose(1, 2)  # (N, 3, P)
        x = self.convs(x).flatten(1)  # (N, C, 4) -> (N, 4 C)
        return self.mlp(x).view(*lead, -1)


class StrandDecoder(nn.Module):
    """(..., features) -> (..., P, 3): the encoder's mirror.

    features: the width of what is decoded (a local feature of grid and point parts); the first
    linear layer maps it to the code width, so the layers after it mirror the encoder exactly.
    """

    def __init__(self, length: int, channels: int, code: int, features: int) -> None:
        super().__init__()
        _check_widths(channels, code)
        self.length, self.channels = length, channels
        self.mlp = MLP([features, code, channels * BOTTOM], final_act=True)
        self.convs = resolution_stack(1, channels, [channels] * _levels(length), "up")
        self.head = nn.Conv1d(channels, 3, 3, padding=1)

    def forward(self, features: torch.Tensor) -> torch.Tensor:
        lead = features.shape[:-1]
        x = self.mlp(features.reshape(-1, features.shape[-1]))  # (N, 4 C)
        x = self.convs(x.view(-1, self.channels, BOTTOM))  # (N, C, 4) -> (N, C, P)
        return self.head(x).transpose(1, 2).reshape(*lead, self.length, 3)
