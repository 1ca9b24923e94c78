"""The design atlas in the GUI's Design studies: load an atlas file, see its heat map, load a cell.

A panel of :class:`ftws.app.Session` (built inside the Design studies
folder), used through :class:`ftws.gui.session.SessionInterface` only. An
atlas (:func:`ftws.atlas`) is uploaded as the JSON-lines file it writes (or
:meth:`ftws.Atlas.to_json`'s document); the panel shows its heat map (the
core's :func:`ftws.atlas_figure` as an image) and two dropdowns, ``l2 / l1``
and ``l3 / l1``, that choose a cell: choosing one outlines its square, says
what it holds and moves the sliders to its design (links, limits, the
atlas's physical limits and failure set) through the session's ``submit``.
**Best cell** chooses the atlas's best. (viser 1.1.1 reports no clicks on a
panel image, so the ratios are chosen, not clicked.)

The reading, the heat map and a cell's design are :mod:`ftws.gui.atlas`; the
texts :mod:`ftws.gui.texts`. This module reads handles, calls them and writes
handles.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .atlas import Atlas
from .gui import texts
from .gui.atlas import HeatMap, LoadedAtlas, cell_design, heat_map, ratio_labels, read_atlas
from .gui.design import check_design, clamp_design
from .gui.session import SessionInterface

__all__ = ["AtlasPanel"]

#: What the image shows before an atlas is loaded (viser needs an image to make one).
_BLANK = np.full((1, 1, 3), 255, np.uint8)


class AtlasPanel:
    """One session's atlas folder: upload, heat map, cell choice.

    Parameters
    ----------
    session : SessionInterface
        The owner: its GUI, lock and submit are used.
    """

    def __init__(self, session: SessionInterface) -> None:
        self.session = session
        #: The atlas loaded, its heat map, and the chosen cell's grid index.
        self.loaded: LoadedAtlas | None = None
        self.heat: HeatMap | None = None
        self.index: tuple[int, int] | None = None
        self._build()

    def _build(self) -> None:
        gui = self.session.gui
        with gui.add_folder("Atlas", expand_by_default=False):
            self.gui_upload = gui.add_upload_button(
                "Load atlas (JSONL or JSON)",
                mime_type=".jsonl,.json",
                hint="An atlas file from ftws atlas --out FILE",
            )
            self.gui_upload.on_upload(self._on_upload)
            self.gui_text = gui.add_markdown(texts.ATLAS_PROMPT)
            self.gui_image = gui.add_image(_BLANK, format="png", visible=False)
            self.gui_l2 = gui.add_dropdown("l2 / l1", ("–",), visible=False)
            self.gui_l3 = gui.add_dropdown("l3 / l1", ("–",), visible=False)
            self.gui_l2.on_update(self._on_ratio)
            self.gui_l3.on_update(self._on_ratio)
            self.gui_best = gui.add_button("Best cell", visible=False)
            self.gui_best.on_click(lambda event: self.choose_best())
            self.gui_cell = gui.add_markdown("", visible=False)

    @property
    def atlas(self) -> Atlas | None:
        """The atlas loaded, or None."""
        return None if self.loaded is None else self.loaded.atlas

    # -- loading -------------------------------------------------------------------------
    def _on_upload(self, event: Any) -> None:
        upload = event.target.value
        self.load(upload.name, upload.content)

    def load(self, name: str, content: bytes) -> bool:
        """Read an atlas file's bytes and show it (what the upload does); False if unreadable."""
        try:
            loaded = read_atlas(name, content)
            heat = heat_map(loaded.atlas)  # matplotlib, outside the session's lock
        except ValueError as exc:
            with self.session.locked():
                self.gui_text.content = texts.atlas_load_failed(exc)
            return False
        atlas = loaded.atlas
        with self.session.batch():
            self.loaded, self.heat, self.index = loaded, heat, None
            self.gui_text.content = texts.atlas_loaded(loaded)
            self.gui_image.image = heat.image
            self.gui_image.visible = True
            for box, values in ((self.gui_l2, atlas.l2_values), (self.gui_l3, atlas.l3_values)):
                labels = ratio_labels(values)
                box.options = labels
                box.value = labels[0]
                box.visible = True
            self.gui_best.visible = True
            self.gui_best.disabled = atlas.best() is None
            self.gui_cell.content = ""
            self.gui_cell.visible = True
        return True

    # -- choosing a cell ---------------------------------------------------------------------
    def _on_ratio(self, event: Any) -> None:
        if event.client is None:  # our own writes of the dropdowns
            return
        atlas = self.atlas
        if atlas is None:
            return
        i = ratio_labels(atlas.l2_values).index(str(self.gui_l2.value))
        j = ratio_labels(atlas.l3_values).index(str(self.gui_l3.value))
        self.choose(i, j)

    def choose(self, i: int, j: int) -> bool:
        """Choose cell ``(i, j)``: outline it, describe it and load its design; False if none."""
        with self.session.locked():
            atlas, heat = self.atlas, self.heat
            if atlas is None or heat is None:
                return False
            n2, n3 = atlas.shape
            if not (0 <= i < n2 and 0 <= j < n3):
                raise ValueError(f"cell index must lie in [0, {n2}) x [0, {n3}), got ({i}, {j})")
            self.index = (i, j)
            self.gui_l2.value = ratio_labels(atlas.l2_values)[i]
            self.gui_l3.value = ratio_labels(atlas.l3_values)[j]
            self.gui_image.image = heat.outlined((i, j))
            cell = atlas.cell(i, j)
            self.gui_cell.content = texts.atlas_cell(atlas, (i, j), cell)
            if cell is None or cell.artificial is None:
                return False
            design, note = clamp_design(cell_design(atlas, cell))
            try:
                check_design(design)
            except ValueError as exc:
                self.gui_cell.content += "  \n" + texts.atlas_cell_rejected(exc)
                return False
            self.session.submit(design, texts.atlas_cell_loaded(cell, note))
            return True

    def choose_best(self) -> bool:
        """Choose the atlas's best cell (what **Best cell** does); False without one."""
        atlas = self.atlas
        best = None if atlas is None else atlas.best()
        return False if best is None else self.choose(*best.index)
