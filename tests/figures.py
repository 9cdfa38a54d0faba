"""What a rendered figure must be: a PNG of the size asked for with something drawn on it."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image
import numpy as np


def assert_drawn_figure(path: Path, min_size=(300, 400), min_ink=0.02) -> None:
    """``path`` is a PNG at least ``min_size`` (rows, columns) pixels, of which at least
    ``min_ink`` are not background white (axes, lines, labels): an empty or failed figure is
    white, a missing one does not load."""
    image = matplotlib.image.imread(path)
    assert image.ndim == 3 and image.shape[0] >= min_size[0] and image.shape[1] >= min_size[1]
    ink = np.any(image[..., :3] < 0.9, axis=-1).mean()
    assert ink >= min_ink, f"{path.name}: only {100 * ink:.2f} % of the pixels drawn"
