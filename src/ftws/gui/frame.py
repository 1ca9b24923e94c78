"""One redraw, computed off the event thread: what a GUI event asks for and what it gets.

An event makes an :class:`UpdateRequest` (the design, a note for the status
line); the session's worker turns it into a :class:`Frame` with
:func:`build_frame` (the engine's regions converted into layers ready to send,
the readout text); the session then writes the frame into the scene.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..kinematics import joint_positions
from ..names import POST_FAILURE, PRE_FAILURE, REGION_NAMES
from ..workspace import Workspace
from .constants import FAILURE_PROBABILITY
from .design import Design, arm_q_deg, compute_design
from .layers import Layer, LayerCache
from .texts import readout_markdown, tolerance_readout
from .tolerance_map import ToleranceLayer

__all__ = [
    "CANDIDATE_REGIONS",
    "Frame",
    "UpdateRequest",
    "arm_points",
    "build_frame",
    "frame_from_workspace",
    "warm_engine_imports",
]

#: The regions whose candidate boundary arcs the candidates layer shows (WF has
#: none of its own: its boundary is made of theirs).
CANDIDATE_REGIONS: tuple[str, ...] = (PRE_FAILURE, *POST_FAILURE)


@dataclass(frozen=True)
class UpdateRequest:
    """What a GUI event asks the worker for.

    Attributes
    ----------
    design : Design
    note : str
        Shown in the status line with the result (e.g. what was clamped).
    candidates : bool
        Also convert the candidate arcs (only needed while they are shown).
    tolerance : bool
        Also build the tolerance-map layer and its readout (only while it is shown).
    failure_probability : tuple of 3 float
        Each joint's failure probability, as typed (checked when used: the
        readout then says what is wrong).
    """

    design: Design
    note: str = ""
    candidates: bool = True
    tolerance: bool = False
    failure_probability: tuple[float, float, float] = FAILURE_PROBABILITY


@dataclass(frozen=True, eq=False)
class Frame:
    """Everything one redraw sends, computed off the event thread.

    Attributes
    ----------
    request : UpdateRequest
    workspace : Workspace
    layers : dict of str to Layer
        Keyed by region name. With a :class:`~ftws.gui.layers.LayerCache`, a
        region the engine did not recompute keeps the previous frame's ``Layer`` object.
    candidates : ndarray, shape (N, 2, 3)
        Candidate arcs of :data:`CANDIDATE_REGIONS` as segments (none unless
        ``request.candidates``). With a cache, the same array object while
        those regions are unchanged.
    arm : ndarray, shape (4, 3)
        Base, elbows and tool point of the arm at :func:`~ftws.gui.design.arm_q_deg`.
    readout : str
        Markdown from :func:`~ftws.gui.texts.readout_markdown`.
    compute_s : float
        Seconds spent in :func:`ftws.compute` and the conversion.
    engine_s : float
        The part of ``compute_s`` spent in :func:`ftws.compute`.
    tolerance : ToleranceLayer or None
        The tolerance-map layer (only if ``request.tolerance``). With a cache,
        the same object while W0 and the ``W_i`` of F are unchanged.
    tolerance_readout : str
        Markdown from :func:`~ftws.gui.texts.tolerance_readout` (``""`` without the layer).
    tolerance_s : float
        The part of ``compute_s`` spent on the tolerance map.
    """

    request: UpdateRequest
    workspace: Workspace
    layers: dict[str, Layer]
    candidates: npt.NDArray[np.float32]
    arm: npt.NDArray[np.float64]
    readout: str
    compute_s: float
    engine_s: float = 0.0
    tolerance: ToleranceLayer | None = None
    tolerance_readout: str = ""
    tolerance_s: float = 0.0

    @property
    def design(self) -> Design:
        """The design this frame shows."""
        return self.request.design


def arm_points(links: Sequence[float], q: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Base, elbows and tool point of the arm at ``q`` (radians), on the plane: shape (4, 3).

    Examples
    --------
    >>> arm_points((1.0, 2.0, 1.0), (0.0, 0.0, 0.0))[:, 0].tolist()
    [0.0, 1.0, 3.0, 4.0]
    """
    joints = np.asarray(joint_positions(list(links), np.asarray(q, dtype=float)), dtype=float)
    return np.column_stack([joints, np.zeros(len(joints))])


def build_frame(request: UpdateRequest, cache: LayerCache | None = None) -> Frame:
    """Compute a design and convert every region for drawing.

    Layer heights are fractions of the reach (:func:`ftws.gui.layout.layer_height`)
    so that WF draws above the others; the sender places each node at its
    height, so the layers themselves do not depend on the reach.

    Parameters
    ----------
    request : UpdateRequest
    cache : LayerCache, optional
        Reuse the drawing data of regions the engine did not recompute; the
        layers (and the candidate array) of those are then the same objects
        as in the previous frame. Without one, everything is converted.

    Raises
    ------
    ValueError
        From :func:`ftws.compute`, for a design the engine rejects.

    Examples
    --------
    >>> design = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> frame = build_frame(UpdateRequest(design))
    >>> frame.layers["WF"].faces.shape[1], frame.arm.shape, frame.tolerance
    (3, (4, 3), None)
    >>> with_map = build_frame(UpdateRequest(design, tolerance=True))
    >>> len(with_map.tolerance.fills), "Expected area" in with_map.tolerance_readout
    (4, True)
    """
    t0 = time.perf_counter()
    ws = compute_design(request.design)
    return frame_from_workspace(request, ws, cache, started=t0, engine_s=time.perf_counter() - t0)


def frame_from_workspace(
    request: UpdateRequest,
    ws: Workspace,
    cache: LayerCache | None = None,
    *,
    started: float | None = None,
    engine_s: float = 0.0,
) -> Frame:
    """Convert the computed workspace of ``request`` into its frame (``build_frame`` after compute).

    Parameters
    ----------
    request : UpdateRequest
    ws : Workspace
        The workspace of ``request.design`` (computed here or in another process).
    cache : LayerCache, optional
        As :func:`build_frame`'s.
    started : float, optional
        ``time.perf_counter()`` when the computation began (the frame's
        ``compute_s`` counts from it); now by default.
    engine_s : float
        Seconds the engine took (the frame's ``engine_s``).

    Examples
    --------
    >>> design = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> ws = compute_design(design)
    >>> frame = frame_from_workspace(UpdateRequest(design), ws, engine_s=0.01)
    >>> frame.workspace is ws, frame.engine_s, frame.layers["WF"].faces.shape[1]
    (True, 0.01, 3)
    """
    t0 = time.perf_counter() if started is None else started
    if cache is None:
        cache = LayerCache()
    design = request.design
    layers = {name: cache.layer(ws, name) for name in REGION_NAMES}
    if request.candidates:
        candidates = cache.candidates(ws, CANDIDATE_REGIONS)
    else:
        candidates = np.zeros((0, 2, 3), np.float32)
    arm = arm_points(design.links, np.deg2rad(np.asarray(arm_q_deg(design))))
    tolerance = None
    tolerance_text = ""
    tolerance_s = 0.0
    if request.tolerance:
        t2 = time.perf_counter()
        tolerance = cache.tolerance(ws)
        tolerance_text = tolerance_readout(tolerance, request.failure_probability)
        tolerance_s = time.perf_counter() - t2
    return Frame(
        request=request,
        workspace=ws,
        layers=layers,
        candidates=candidates,
        arm=arm,
        readout=readout_markdown(ws),
        compute_s=time.perf_counter() - t0,
        engine_s=engine_s,
        tolerance=tolerance,
        tolerance_readout=tolerance_text,
        tolerance_s=tolerance_s,
    )


def warm_engine_imports() -> None:
    """Import the modules the engine loads only when first needed (scipy.spatial, scipy.optimize).

    ``import ftws`` leaves them out (0.3 s each); a long-running GUI imports
    them once at its start, so that no frame of a drag waits for them (the
    first boundary whose loops need an assignment stalled one frame by 0.5 s).

    Examples
    --------
    >>> warm_engine_imports()
    >>> import sys
    >>> "scipy.optimize" in sys.modules and "scipy.spatial" in sys.modules
    True
    """
    import scipy.optimize  # noqa: F401
    import scipy.spatial  # noqa: F401
