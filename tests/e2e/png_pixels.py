"""How bright a screenshot's brightest pixels are (the PNG decoded in Python with Pillow), for
the night-mode checks."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image


@dataclass
class Brightness:
    max_red: int
    max_green: int
    max_blue: int
    near_white: int  #: pixels with every channel ≥ 200
    brightest: tuple[int, int, int]  #: the pixel with the largest R + G + B

    def __str__(self) -> str:
        return (f"max R {self.max_red}, G {self.max_green}, B {self.max_blue}; near-white pixels "
                f"{self.near_white}; brightest {self.brightest}")


def brightness(path: Path) -> Brightness:
    with Image.open(path) as img:
        px = np.asarray(img.convert("RGB"), dtype=np.int32)
    total = px.sum(axis=2)
    y, x = np.unravel_index(np.argmax(total), total.shape)
    return Brightness(int(px[:, :, 0].max()), int(px[:, :, 1].max()), int(px[:, :, 2].max()),
                      int((px.min(axis=2) >= 200).sum()), tuple(int(v) for v in px[y, x]))
