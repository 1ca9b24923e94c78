"""The derivative of a region's exact area with respect to each link length and joint limit.

Moving a parameter ``p`` moves each true boundary piece; the area changes by
the boundary integral of the pieces' normal speed, ``dA/dp = sum over pieces of
the integral of v_n ds``. Every piece is the image of configurations ``q(s)``
that sit on some limit faces (the family's ``q_j=...`` tokens: joint ``j`` on an
end of its range in that region, artificial in ``W0`` and for the locked joint,
physical for the others); a fold (``nJ = 0``) or an extreme lock angle adds no
speed of its own (the envelope theorem: its own motion is along the piece). So
a point of a piece moves with the parameter as the face it sits on moves: by
the Jacobian's column ``J_j(q)`` for the limit of joint ``j``, by ``e(q_1 +
... + q_k)`` for the length ``l_k``. A corner trace (two elbow branches ``qa``,
``qb`` on two faces at one lock angle) moves as the meeting point of the two
faces' images: the displacement ``d`` with ``n_a . d = n_a . u_a`` and ``n_b .
d = n_b . u_b`` (``u`` each face's motion, ``n`` its image's normal there).

The integrals are taken by Gauss-Legendre quadrature on each piece's
parameter (stretched so that the speed's 1/sqrt growth where two corner
members meet stays integrable). A piece on two coincident arcs that move
differently (the two ends of a symmetric range often map to one circle) is
a kink of the area: the derivative is one-sided there, and those parameters
get the central finite difference instead, named in ``kinks``. The tests
check every derivative against central finite differences of
:func:`ftws.compute`.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .angles import JointLimits
from .curves import Arc, ParamCurve
from .kinematics import forward_kinematics
from .meetings import arc_param
from .membership import locked_configurations
from .names import JOINTS, PRE_FAILURE, locked_joint
from .regions import Region
from .robot import Robot
from .tolerances import (
    AREA_ROUNDING,
    GRADIENT_NODES,
    GRADIENT_PARTIAL_STEP,
    GRADIENT_STEP_DEG,
    GRADIENT_STEP_LENGTH,
    KINK_TOL,
    TANGENT_TOL,
)

__all__ = ["AreaGradient", "area_gradient"]

Array = npt.NDArray[np.float64]
Pair = tuple[float, float]

_FACE = re.compile(r"q(\d)=")


@dataclass(frozen=True)
class AreaGradient:
    """Derivatives of one region's area (link-length units squared).

    ``links[k]`` per unit of ``l_{k+1}``; ``artificial[j]`` and ``physical[j]``
    are ``(d/d lower, d/d upper)`` of joint ``j + 1``'s limits **per degree**
    (``physical[j]`` is None for a joint without physical limits; a full-circle
    range has no ends and gets zeros). ``method`` is ``"boundary"`` (the
    boundary integral) or ``"finite differences"`` (a region whose area came
    from the whole-arrangement fallback). ``kinks`` names the parameters
    (``"L2"``, ``"A3.lo"``, ``"B1.hi"``) at which the area is not differentiable:
    theirs is the mean of the two one-sided derivatives, by finite differences.
    """

    region: str
    links: tuple[float, float, float]
    artificial: tuple[Pair, Pair, Pair]
    physical: tuple[Pair | None, Pair | None, Pair | None]
    method: str
    kinks: tuple[str, ...] = ()

    def items(self) -> list[tuple[str, float]]:
        """``(name, derivative)`` for each parameter: ``L1``..``L3``, ``A1.lo``..``A3.hi``, ``B..``.

        >>> g = AreaGradient("W0", (1.0, 2.0, 3.0), ((0.0, 0.5),) * 3, (None,) * 3, "boundary")
        >>> g.items()[:4]
        [('L1', 1.0), ('L2', 2.0), ('L3', 3.0), ('A1.lo', 0.0)]
        """
        out = [(_param_name(("link", k)), v) for k, v in zip(JOINTS, self.links)]
        for kind, pairs in (("artificial", self.artificial), ("physical", self.physical)):
            for j, pair in zip(JOINTS, pairs):
                if pair is not None:
                    out += [(_param_name((kind, j, end)), pair[end]) for end in (0, 1)]
        return out


def _phis(q: Array) -> Array:
    """Absolute link angles ``q1, q1 + q2, q1 + q2 + q3``, shape (..., 3)."""
    return np.cumsum(q, axis=-1)


def _link_velocity(q: Array, k: int) -> Array:
    """``d f / d l_k`` at fixed joints: the unit vector of link ``k``, shape (..., 2)."""
    phi = _phis(q)[..., k - 1]
    return np.stack([np.cos(phi), np.sin(phi)], axis=-1)


def _joint_velocity(links: Sequence[float], q: Array, j: int) -> Array:
    """``d f / d q_j``: column ``j`` of the Jacobian, shape (..., 2)."""
    phi = _phis(q)
    out = np.zeros(q.shape[:-1] + (2,))
    for k in range(j, 4):
        out[..., 0] -= links[k - 1] * np.sin(phi[..., k - 1])
        out[..., 1] += links[k - 1] * np.cos(phi[..., k - 1])
    return out


def _end_index(value: Array, lim: JointLimits) -> int:
    """0 where the joint sits on the lower end of ``lim``, 1 on the upper (by the median)."""
    d_lo = np.abs(np.angle(np.exp(1j * (value - lim.lower))))
    d_hi = np.abs(np.angle(np.exp(1j * (value - lim.upper))))
    return 0 if float(np.median(d_lo)) <= float(np.median(d_hi)) else 1


def _ranges_of(robot: Robot, region: str) -> tuple[JointLimits, JointLimits, JointLimits]:
    return robot.artificial if region == PRE_FAILURE else robot.ranges_locked(locked_joint(region))


def _limit_kind(region: str, joint: int) -> str:
    """Which limits a face of ``joint`` is in ``region``: ``"artificial"`` or ``"physical"``."""
    if region == PRE_FAILURE or locked_joint(region) == joint:
        return "artificial"
    return "physical"


# One parameter: ("link", k) or (kind, joint, end), with kind "artificial" or "physical".
Param = tuple[object, ...]


def _piece_rates(
    robot: Robot, family: str, t: Array, curve: ArcOrParam, orientation: int
) -> dict[Param, Array]:
    """Each parameter's ``v_n |T|`` at the quadrature parameters ``t`` of one piece."""
    part, _, fam = family.partition(":")
    links = robot.links
    q = curve.joints(t)
    tangent = curve.tangent(t)
    # Outward normal times |T|: the region lies on the left for orientation +1.
    normal = orientation * np.stack([tangent[:, 1], -tangent[:, 0]], axis=-1)
    ranges = _ranges_of(robot, part)
    out: dict[Param, Array] = {}

    def add(key: Param, rate: Array) -> None:
        out[key] = out.get(key, 0.0) + rate

    if fam.startswith("corner"):
        locked = locked_joint(part)
        if isinstance(curve, Arc) and locked != 1:
            return _concentric_rates(robot, part, locked, curve, t, normal, ranges)
        faces = [int(j) for j in _FACE.findall(fam)]
        qa = q
        qb = _other_branch(robot, qa, locked)
        ja, jb = faces
        ka, kb = 6 - locked - ja, 6 - locked - jb
        ta, tb = _joint_velocity(links, qa, ka), _joint_velocity(links, qb, kb)
        na = np.stack([-ta[:, 1], ta[:, 0]], axis=-1)
        nb = np.stack([-tb[:, 1], tb[:, 0]], axis=-1)
        ends_a = _end_index(qa[:, ja - 1], ranges[ja - 1])
        ends_b = _end_index(qb[:, jb - 1], ranges[jb - 1])

        def corner(ua: Array, ub: Array) -> Array:
            # Solve [na; nb] d = [na . ua, nb . ub] for each point, then d . normal.
            ra = np.einsum("ij,ij->i", na, ua)
            rb = np.einsum("ij,ij->i", nb, ub)
            det = na[:, 0] * nb[:, 1] - na[:, 1] * nb[:, 0]
            dx = (ra * nb[:, 1] - rb * na[:, 1]) / det
            dy = (na[:, 0] * rb - nb[:, 0] * ra) / det
            return dx * normal[:, 0] + dy * normal[:, 1]

        zero = np.zeros_like(ta)
        add((_limit_kind(part, ja), ja, ends_a), corner(_joint_velocity(links, qa, ja), zero))
        add((_limit_kind(part, jb), jb, ends_b), corner(zero, _joint_velocity(links, qb, jb)))
        for k in JOINTS:
            add(("link", k), corner(_link_velocity(qa, k), _link_velocity(qb, k)))
        return out

    for j in sorted({int(j) for j in _FACE.findall(fam)}):
        lim = ranges[j - 1]
        if lim.is_full:
            continue
        rate = np.einsum("ij,ij->i", _joint_velocity(links, q, j), normal)
        add((_limit_kind(part, j), j, _end_index(q[:, j - 1], lim)), rate)
    for k in JOINTS:
        add(("link", k), np.einsum("ij,ij->i", _link_velocity(q, k), normal))
    return out


ArcOrParam = Arc | ParamCurve


def _concentric_rates(
    robot: Robot,
    part: str,
    locked: int,
    arc: Arc,
    t: Array,
    normal: Array,
    ranges: Sequence[JointLimits],
) -> dict[Param, Array]:
    """A concentric corner trace (:func:`ftws.boundaries._concentric_trace`): its radius's rates.

    Both faces are the two ends of one joint ``j``, and both turn the tip about
    the base: at the lock angle ``theta*`` where the two radii ``r(theta, v)`` agree,
    the whole circle is a corner. A parameter moves ``theta*`` (the radii keep
    agreeing) and so the radius, ``dr*/dp = r_a,p + r_a,theta dtheta*/dp``; the
    partial derivatives of the closed-form radius are taken by central differences.
    """
    j = next(k for k in JOINTS if k not in (1, locked))
    lim = ranges[j - 1]
    theta = arc.fixed[locked - 1]
    va = arc.fixed[j - 1]
    end_a = _end_index(np.array([va]), lim)
    vb = lim.upper if end_a == 0 else lim.lower

    def radius(links: Sequence[float], th: float, v: float) -> float:
        q = [0.0, 0.0, 0.0]
        q[locked - 1], q[j - 1] = th, v
        x, y = forward_kinematics(links, np.array(q))
        return math.hypot(float(x), float(y))

    links = list(robot.links)
    h = GRADIENT_PARTIAL_STEP

    def gap(ls: Sequence[float], th: float, da: float, db: float) -> float:
        return radius(ls, th, va + da) - radius(ls, th, vb + db)

    d_theta = (radius(links, theta + h, va) - radius(links, theta - h, va)) / (2 * h)
    g_theta = (gap(links, theta + h, 0, 0) - gap(links, theta - h, 0, 0)) / (2 * h)
    rates: dict[Param, float] = {}

    def chain(r_p: float, g_p: float) -> float:
        return r_p - d_theta * g_p / g_theta

    for end, key in ((end_a, "a"), (1 - end_a, "b")):
        if key == "a":
            r_p = (radius(links, theta, va + h) - radius(links, theta, va - h)) / (2 * h)
            g_p = (gap(links, theta, h, 0) - gap(links, theta, -h, 0)) / (2 * h)
        else:
            r_p = 0.0
            g_p = (gap(links, theta, 0, h) - gap(links, theta, 0, -h)) / (2 * h)
        rates[(_limit_kind(part, j), j, end)] = chain(r_p, g_p)
    for k in JOINTS:

        def moved(s: float, k: int = k) -> list[float]:
            out = list(links)
            out[k - 1] += s
            return out

        r_p = (radius(moved(h), theta, va) - radius(moved(-h), theta, va)) / (2 * h)
        g_p = (gap(moved(h), theta, 0, 0) - gap(moved(-h), theta, 0, 0)) / (2 * h)
        rates[("link", k)] = chain(r_p, g_p)
    # The circle about the base moves radially: v_n |T| = dr*/dp (e_r . normal).
    e_r = np.stack([np.cos(t), np.sin(t)], axis=-1)
    radial = np.einsum("ij,ij->i", e_r, normal)
    return {key: rate * radial for key, rate in rates.items()}


def _other_branch(robot: Robot, qa: Array, locked: int) -> Array:
    """The second elbow branch reaching the same points at the same lock angles as ``qa``."""
    pts = forward_kinematics(robot.links, qa)
    theta = qa[:, locked - 1][:, None]
    full = [JointLimits.full()] * 3
    _, both = locked_configurations(robot.links, pts, locked, theta, full)
    both = both[:, 0]  # (N, 2, 3)
    gap = np.abs(np.angle(np.exp(1j * (both - qa[:, None, :])))).sum(axis=-1)
    return both[np.arange(len(qa)), np.argmax(gap, axis=1)]


def boundary_gradient(
    robot: Robot, region: Region, parts: dict[str, Region] | None = None
) -> tuple[dict[Param, float], set[Param]]:
    """``dA/dp`` of one region for each parameter its boundary moves with (radians, lengths).

    Also returns the parameters at which the area has a kink: a true piece
    that lies on two candidate arcs that move differently with them (the two
    ends of a symmetric range often map to one circle). One side's arc binds
    for an increase of such a parameter, the other's for a decrease, so the
    area has two one-sided derivatives there and the integral gives neither.
    ``parts`` are the regions whose pieces a piece of WF may come from: their
    candidates are searched too (a part keeps only one of coincident arcs).
    """
    # Gauss-Legendre in s, t = ta + (tb - ta) (1 - cos(pi s)) / 2: where two corner
    # members meet (their circles tangent) the speed grows as 1 / sqrt(t - ta), and
    # dt/ds vanishes there as fast, so the integrand stays smooth.
    x, w = np.polynomial.legendre.leggauss(GRADIENT_NODES)
    s = 0.5 * (x + 1.0)
    shape = 0.5 * (1.0 - np.cos(np.pi * s))
    dshape = 0.25 * np.pi * np.sin(np.pi * s) * w  # d shape / ds times the weights of ds
    own = [c for c in region.candidates if isinstance(c, Arc)]
    arcs_of = {
        name: [c for c in part.candidates if isinstance(c, Arc)]
        for name, part in (parts or {}).items()
    }
    near = TANGENT_TOL * robot.reach
    total: dict[Param, float] = {}
    kinks: set[Param] = set()
    for bp in region.boundary:
        piece = bp.piece
        span = piece.tb - piece.ta
        t = piece.ta + span * shape
        curve = piece.curve
        rates = _integral(_piece_rates(robot, bp.family, t, curve, bp.orientation), span, dshape)
        if isinstance(curve, Arc):
            mid = np.array([0.5 * (piece.ta + piece.tb)])
            for other in own + arcs_of.get(bp.family.partition(":")[0], []):
                if (
                    other is curve
                    or math.dist(other.center, curve.center) > near
                    or abs(other.radius - curve.radius) > near
                    or not np.isfinite(arc_param(mid, other.phi0, other.span))[0]
                ):
                    continue
                other_rates = _piece_rates(robot, other.family, t, other, bp.orientation)
                others = _integral(other_rates, span, dshape)
                for key in set(rates) | set(others):
                    a, b = rates.get(key, 0.0), others.get(key, 0.0)
                    if abs(a - b) > KINK_TOL * (abs(a) + abs(b)) + AREA_ROUNDING:
                        kinks.add(key)
        for key, value in rates.items():
            total[key] = total.get(key, 0.0) + value
    return total, kinks


def _integral(rates: dict[Param, Array], span: float, weights: Array) -> dict[Param, float]:
    """Each rate's quadrature over a piece of parameter length ``span``."""
    return {key: float(span * np.dot(weights, rate)) for key, rate in rates.items()}


def area_gradient(robot: Robot, name: str, regions: dict[str, Region]) -> AreaGradient:
    """The gradient of region ``name``'s area, by the boundary integral where it can.

    ``regions`` are the robot's computed regions (:attr:`ftws.Workspace.regions`).
    The parameters where the area has a kink (see :func:`boundary_gradient`)
    get the central finite difference of :func:`ftws.compute_robot` (the mean
    of the two one-sided derivatives) and are listed in ``kinks``; a region
    whose area came from the whole-arrangement fallback is differentiated by
    finite differences throughout (GRADIENT_STEP_DEG, GRADIENT_STEP_LENGTH).
    """
    region = regions[name]
    if region.exact_area:
        rates, kinked = boundary_gradient(robot, region, regions)
        method = "boundary"
        if kinked:
            rates.update(_finite_differences(robot, name, kinked))
    else:
        rates, kinked = _finite_differences(robot, name, None), set()
        method = "finite differences"
    deg = math.pi / 180.0

    def pair(kind: str, j: int, lim: JointLimits | None) -> Pair | None:
        if lim is None:
            return None
        return (rates.get((kind, j, 0), 0.0) * deg, rates.get((kind, j, 1), 0.0) * deg)

    art = [pair("artificial", j, robot.artificial[j - 1]) for j in JOINTS]
    phys = [pair("physical", j, robot.physical[j - 1]) for j in JOINTS]
    lengths = [rates.get(("link", k), 0.0) for k in JOINTS]
    return AreaGradient(
        region=name,
        links=(lengths[0], lengths[1], lengths[2]),
        artificial=(_known(art[0]), _known(art[1]), _known(art[2])),
        physical=(phys[0], phys[1], phys[2]),
        method=method,
        kinks=tuple(sorted(_param_name(key) for key in kinked)),
    )


def _known(pair: Pair | None) -> Pair:
    assert pair is not None  # artificial limits always exist
    return pair


def _param_name(key: Param) -> str:
    """``"L2"``, ``"A3.lo"``, ``"B1.hi"``: a parameter as the GUI and the sweeps name it."""
    if key[0] == "link":
        return f"L{key[1]}"
    letter = "A" if key[0] == "artificial" else "B"
    return f"{letter}{key[1]}.{'lo' if key[2] == 0 else 'hi'}"


def _finite_differences(robot: Robot, name: str, only: set[Param] | None) -> dict[Param, float]:
    """Central differences of the area for each parameter (all when ``only`` is None).

    Where one side of a step is not a valid design (a physical limit moved
    inside the artificial range it bounds), the difference is one-sided.
    """
    from .workspace import compute_robot

    d = robot.design()

    def slope(key: Param, h: float, per: float) -> float:
        """The area's slope in ``key``, stepped by ``h`` (its unit) and divided by ``per``."""
        values: list[float | None] = []
        for s in (h, -h):
            links = list(d.links)
            art = [list(a) for a in d.artificial]
            phys = [None if b is None else list(b) for b in d.physical]
            if key[0] == "link":
                links[int(key[1]) - 1] += s  # type: ignore[call-overload]
            else:
                row = (art if key[0] == "artificial" else phys)[int(key[1]) - 1]  # type: ignore[call-overload]
                assert row is not None
                row[int(key[2])] += s  # type: ignore[call-overload]
            try:
                other = Robot.from_degrees(links, art, phys, d.failures)
            except ValueError:
                values.append(None)
                continue
            values.append(compute_robot(other).area(name))
        up, down = values
        if up is None and down is None:
            return 0.0
        if up is None or down is None:
            base = compute_robot(robot).area(name)
            return (up - base) / per if up is not None else (base - down) / per  # type: ignore[operator]
        return (up - down) / (2 * per)

    keys: list[Param] = [("link", k) for k in JOINTS]
    for kind in ("artificial", "physical"):
        for j in JOINTS:
            lim = robot.artificial[j - 1] if kind == "artificial" else robot.physical[j - 1]
            if lim is not None and not lim.is_full:
                keys += [(kind, j, 0), (kind, j, 1)]
    h_len = GRADIENT_STEP_LENGTH * robot.reach
    return {
        key: slope(key, h_len, h_len)
        if key[0] == "link"
        else slope(key, GRADIENT_STEP_DEG, math.radians(GRADIENT_STEP_DEG))
        for key in keys
        if only is None or key in only
    }
