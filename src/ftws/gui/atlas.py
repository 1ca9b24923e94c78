"""The design atlas in the GUI: reading an uploaded atlas file, its heat map, a cell's design.

An atlas (:func:`ftws.atlas`) holds the best design for each pair of link
proportions ``(l2/l1, l3/l1)``. The Design studies panel loads one
(:func:`read_atlas`: the JSON-lines file :func:`ftws.atlas` writes, or
:meth:`ftws.Atlas.to_json`'s document), shows its heat map
(:func:`heat_map`: the core's :func:`ftws.atlas_figure` as an image, with
each cell's square in pixels so that the chosen cell can be outlined), and
loads the design of the chosen cell into the explorer (:func:`cell_design`).
Cells are chosen by their two ratios (:func:`ratio_labels`): viser 1.1.1
reports no clicks on a panel image.
"""

from __future__ import annotations

import json
import os
import tempfile
import threading
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ..atlas import Atlas, AtlasCell, atlas_figure
from ..robot import Design

__all__ = [
    "FIGURE_LOCK",
    "HEAT_MAP_DPI",
    "HeatMap",
    "LoadedAtlas",
    "cell_design",
    "heat_map",
    "ratio_labels",
    "read_atlas",
]

#: Held while matplotlib draws a figure: its font cache is shared by every session.
FIGURE_LOCK = threading.Lock()
#: Resolution of the heat map image (the core's figure is 6.4 x 5.2 inches).
HEAT_MAP_DPI = 90
#: Width of the outline around the chosen cell, in pixels.
_OUTLINE_PX = 3
#: Colour of that outline (black reads on every viridis colour and on grey).
_OUTLINE_RGB = (0, 0, 0)
#: Significant digits tried for the ratio labels, fewest first, until they differ.
_LABEL_DIGITS = (3, 4, 6, 9, 12, 17)


@dataclass(frozen=True, eq=False)
class LoadedAtlas:
    """An atlas read from a file, and what the reader had to say about it.

    Attributes
    ----------
    atlas : Atlas
    name : str
        The file's name.
    note : str
        ``""``, or a warning of the reader (a cut-off last line was ignored).
    """

    atlas: Atlas
    name: str
    note: str = ""


def read_atlas(name: str, content: bytes) -> LoadedAtlas:
    r"""Read an uploaded atlas file: JSON lines (:func:`ftws.atlas`'s ``out``) or one JSON document.

    Parameters
    ----------
    name : str
        The file's name, used in messages.
    content : bytes
        Its bytes (UTF-8 text).

    Raises
    ------
    ValueError
        For a file that is not an atlas, naming the file and what is wrong.

    Examples
    --------
    >>> text = b'{"ftws_atlas": 1, "total_length": 3, "l2_ratio": [1, 2, 2], "l3_ratio": [1, 1, 1]}'
    >>> read_atlas("a.jsonl", text + b"\n").atlas.shape
    (2, 1)
    >>> read_atlas("a.json", b"[1, 2]")
    Traceback (most recent call last):
    ...
    ValueError: a.json: not an ftws atlas: expected a JSON object with "ftws_atlas", got list
    """
    try:
        text = content.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{name}: not a text file ({exc.reason} at byte {exc.start})") from None
    try:
        json.loads(text)
    except json.JSONDecodeError:
        return _read_lines(name, content)  # several JSON values: the JSON-lines file
    try:
        return LoadedAtlas(Atlas.from_json(text), name)
    except ValueError as exc:
        raise ValueError(f"{name}: {exc}") from None


def _read_lines(name: str, content: bytes) -> LoadedAtlas:
    """:meth:`ftws.Atlas.from_jsonl` of the bytes, through a temporary file."""
    with tempfile.TemporaryDirectory(prefix="ftws-atlas-") as folder:
        path = Path(folder) / "upload.jsonl"
        path.write_bytes(content)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                atlas = Atlas.from_jsonl(path)
            except ValueError as exc:
                message = str(exc).replace(repr(os.fspath(path)), name)
                raise ValueError(
                    message if message.startswith(name) else f"{name}: {message}"
                ) from None
        notes = [str(w.message).replace(repr(os.fspath(path)), name) for w in caught]
    return LoadedAtlas(atlas, name, " ".join(notes))


def ratio_labels(values: Sequence[float]) -> tuple[str, ...]:
    """Dropdown labels of a grid's ratios: as few digits as keep them apart.

    Examples
    --------
    >>> ratio_labels([0.2, 0.6, 1.0])
    ('0.2', '0.6', '1')
    >>> ratio_labels([1.0, 1.0001])
    ('1', '1.0001')
    """
    for digits in _LABEL_DIGITS:
        labels = tuple(f"{v:.{digits}g}" for v in values)
        if len(set(labels)) == len(labels):
            return labels
    return tuple(repr(float(v)) for v in values)


def cell_design(atlas: Atlas, cell: AtlasCell) -> Design:
    """The design of an atlas cell: its links and best limits, the atlas's physical limits and F.

    Raises
    ------
    ValueError
        For a failed cell, which has no design (the message gives its error).

    Examples
    --------
    >>> a = Atlas.from_json('{"ftws_atlas": 1, "total_length": 3, "l2_ratio": [1, 1, 1],'
    ...     ' "l3_ratio": [1, 1, 1], "failures": [2, 3], "cells": [{"index": [0, 0],'
    ...     ' "l2_ratio": 1, "l3_ratio": 1, "links": [1, 1, 1], "artificial": [[-18, 18],'
    ...     ' [-111, 111], [-111, 111]], "area": 3.5, "pieces": 1, "success": true,'
    ...     ' "evaluations": 1, "seconds": 1, "seed": 0}]}')
    >>> d = cell_design(a, a.cells[0])
    >>> d.links, d.artificial[1], d.failures
    ((1.0, 1.0, 1.0), (-111.0, 111.0), (2, 3))
    """
    if cell.artificial is None:
        i, j = cell.index
        raise ValueError(f"cell ({i}, {j}) failed and has no design: {cell.error}")
    return Design.from_values(cell.links, cell.artificial, atlas.physical, atlas.failures)


@dataclass(frozen=True, eq=False)
class HeatMap:
    """The atlas's heat map as an image, and where each cell's square is in it.

    Attributes
    ----------
    image : ndarray of uint8, shape (H, W, 3)
    boxes : dict of (i, j) to (x0, y0, x1, y1)
        Each grid cell's square in pixels: columns ``x0 <= x < x1``, rows
        ``y0 <= y < y1`` (rows from the top).
    """

    image: npt.NDArray[np.uint8]
    boxes: dict[tuple[int, int], tuple[int, int, int, int]]

    def outlined(self, index: tuple[int, int] | None) -> npt.NDArray[np.uint8]:
        """The image with the square of cell ``index`` outlined (a copy; ``None``: none).

        Examples
        --------
        >>> hm = HeatMap(np.full((10, 10, 3), 255, np.uint8), {(0, 0): (2, 2, 8, 8)})
        >>> int(hm.outlined((0, 0))[2, 5, 0]), int(hm.outlined(None)[2, 5, 0])
        (0, 255)
        """
        out = self.image.copy()
        if index is None or index not in self.boxes:
            return out
        x0, y0, x1, y1 = self.boxes[index]
        w = _OUTLINE_PX
        for rows, cols in (
            (slice(y0, y0 + w), slice(x0, x1)),
            (slice(y1 - w, y1), slice(x0, x1)),
            (slice(y0, y1), slice(x0, x0 + w)),
            (slice(y0, y1), slice(x1 - w, x1)),
        ):
            out[rows, cols] = _OUTLINE_RGB
        return out


def heat_map(atlas: Atlas, *, dpi: float = HEAT_MAP_DPI) -> HeatMap:
    """Render :func:`ftws.atlas_figure` into an RGB image and locate every cell's square.

    Examples
    --------
    >>> a = Atlas.from_json('{"ftws_atlas": 1, "total_length": 3, "l2_ratio": [1, 2, 2],'
    ...     ' "l3_ratio": [1, 2, 3], "cells": []}')
    >>> hm = heat_map(a, dpi=40)
    >>> hm.image.dtype, hm.image.shape[2], sorted(hm.boxes)[-1]
    (dtype('uint8'), 3, (1, 2))
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.collections import QuadMesh

    with FIGURE_LOCK:
        fig = atlas_figure(atlas)
        canvas = FigureCanvasAgg(fig)
        fig.set_dpi(dpi)
        canvas.draw()
        image = np.asarray(canvas.buffer_rgba())[:, :, :3].copy()
        ax = fig.axes[0]
        # The squares as drawn: the corners of the heat map's mesh, (n3 + 1, n2 + 1, 2)
        # in data coordinates, then in pixels (display y runs up, image rows down).
        (mesh,) = [c for c in ax.collections if isinstance(c, QuadMesh)]
        corners = np.asarray(mesh.get_coordinates(), dtype=float)
        pixels = ax.transData.transform(corners.reshape(-1, 2)).reshape(corners.shape)
        height = image.shape[0]
        boxes = {}
        for j in range(corners.shape[0] - 1):
            for i in range(corners.shape[1] - 1):
                (xa, ya), (xb, yb) = pixels[j, i], pixels[j + 1, i + 1]
                x0, x1 = sorted((int(round(xa)), int(round(xb))))
                y0, y1 = sorted((height - int(round(ya)), height - int(round(yb))))
                boxes[(i, j)] = (x0, y0, x1, y1)
    return HeatMap(image=image, boxes=boxes)
