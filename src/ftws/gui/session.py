"""The session interface: all a panel may use of the browser tab (session) it lives in.

A *session* (:class:`ftws.app.Session`) is one browser tab: its design, its
GUI and scene, its worker. A *panel* (the design studies, the inspector) adds
controls and scene nodes to a session and reacts to its frames; it talks to
the session only through :class:`SessionInterface`, never through the
session's own members, so a panel can be read, tested and changed alone.

Threading: GUI callbacks run in viser's thread pool, frames arrive on the
session's worker thread and panels may run threads of their own. Every write
to the session's state, handles or scene happens under :meth:`locked`; the
frame callbacks run under it already.
"""

from __future__ import annotations

from collections.abc import Callable
from contextlib import AbstractContextManager
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt

from .design import Design
from .frame import Frame

__all__ = ["SessionInterface"]


class SessionInterface(Protocol):
    """What a panel may use of its session.

    ``gui``, ``scene`` and ``camera`` are viser objects; they are typed
    ``Any`` here because this package never imports viser.
    """

    @property
    def gui(self) -> Any:
        """The GUI to add the panel's controls to (viser's ``GuiApi`` of the tab)."""

    @property
    def scene(self) -> Any:
        """The scene to add the panel's nodes to (viser's ``SceneApi`` of the tab)."""

    @property
    def camera(self) -> Any | None:
        """The tab's camera (viser's ``CameraHandle``), or ``None`` for a server-wide session."""

    @property
    def name(self) -> str:
        """A short name of the session for thread names: the client id, or ``"server"``."""

    @property
    def design(self) -> Design:
        """The design the controls show now (newer than :attr:`frame`'s while computing)."""

    @property
    def frame(self) -> Frame | None:
        """The last frame drawn, or ``None`` before the first one."""

    @property
    def failure_probability(self) -> tuple[float, float, float]:
        """Each joint's failure probability as the tolerance map's boxes show it (unchecked)."""

    def locked(self) -> AbstractContextManager[object]:
        """Hold the session's lock (re-entrant) while reading or writing its state or handles."""

    def batch(self) -> AbstractContextManager[None]:
        """Hold the lock and send every GUI and scene write of the block to the browser at once."""

    def submit(self, design: Design, note: str = "") -> None:
        """Make ``design`` current: move the controls to it and compute and draw it.

        ``note`` is shown in the status line with the result.
        """

    def subscribe(self, on_frame: Callable[[Frame], None]) -> None:
        """Call ``on_frame(frame)`` after each frame is drawn (worker thread, under the lock).

        Subscribers are called in the order they subscribed, inside the
        frame's batch, so their writes reach the browser with the frame.
        """

    def draw_arm(self, points: npt.NDArray[np.float64], reach: float) -> None:
        """Draw the arm through ``points`` (base to tool, shape (n, 3)); ``reach`` sets its size."""

    def fit_camera(self) -> None:
        """Look straight down at the plane, the current design's whole reach in view."""

    def set_click_handler(
        self, handler: Callable[[tuple[float, float]], None] | None, mode: str = ""
    ) -> None:
        """Take the plane's clicks: ``handler(point)`` instead of the point inspector.

        While a handler is set, a click on the plane calls it with the world
        point ``(x, y)`` (viser's thread pool, not under the lock) and the
        status line shows ``mode``; ``None`` gives the clicks back to the inspector.
        """
