"""Every tolerance of the core is named once, in ``ftws.tolerances`` (issue 9)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import ftws.tolerances as tol

SRC = Path(__file__).resolve().parents[1] / "src" / "ftws"
# The GUI's own thresholds (camera, click rays, cube drawing) are named in ftws.gui.
CORE = sorted(
    p
    for p in SRC.glob("*.py")
    if p.name != "tolerances.py" and not p.name.startswith("app") and p.name != "__init__.py"
)


def _small_floats(path: Path) -> list[tuple[int, float]]:
    """Float literals below 1e-3 in magnitude (not zero) of a module, with their lines."""
    tree = ast.parse(path.read_text())
    return [
        (node.lineno, node.value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Constant)
        and isinstance(node.value, float)
        and 0.0 < abs(node.value) < 1e-3
    ]


def test_the_core_modules_are_found() -> None:
    names = {p.stem for p in CORE}
    assert {"regions", "arrangement", "meetings", "membership", "workspace"} <= names


@pytest.mark.parametrize("path", CORE, ids=lambda p: p.stem)
def test_no_bare_tolerance_in_a_core_module(path: Path) -> None:
    assert _small_floats(path) == [], f"{path.name}: name these in ftws/tolerances.py"


def test_the_check_sees_a_bare_tolerance(tmp_path: Path) -> None:
    module = tmp_path / "m.py"
    module.write_text('"""1e-9 in a docstring is text."""\nx = abs(y) < 1e-9 * scale\n')
    assert _small_floats(module) == [(2, 1e-9)]


def test_every_tolerance_is_exported_once() -> None:
    names = [n for n in dir(tol) if n.isupper() and not n.startswith("_")]
    assert sorted(tol.__all__) == sorted(set(tol.__all__))
    assert set(names) <= set(tol.__all__)
