"""The walls of the GUI: ftws.gui needs no viser, panels use only the session interface."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2] / "src" / "ftws"
GUI_PACKAGE = sorted((SRC / "gui").glob("*.py"))
VISER_SIDE = sorted(SRC.glob("app*.py"))
PANELS = [
    SRC / "app_studies.py",
    SRC / "app_inspector.py",
    SRC / "app_scene.py",
    SRC / "app_atlas.py",
    SRC / "app_task.py",
]


def _imports(path: Path) -> list[tuple[str, list[str]]]:
    """(module, names) of every import in ``path``, TYPE_CHECKING blocks included."""
    out: list[tuple[str, list[str]]] = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out += [(alias.name, []) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            module = "." * node.level + (node.module or "")
            out.append((module, [alias.name for alias in node.names]))
    return out


def test_importing_the_gui_package_loads_no_viser() -> None:
    code = "import sys, ftws.gui, ftws.gui.session; print('viser' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize("path", GUI_PACKAGE, ids=lambda p: p.name)
def test_no_gui_module_imports_viser(path: Path) -> None:
    modules = [module for module, _ in _imports(path)]
    assert not [m for m in modules if m.split(".")[0] == "viser"], path.name


@pytest.mark.parametrize("path", GUI_PACKAGE + VISER_SIDE, ids=lambda p: p.name)
def test_no_gui_module_imports_another_modules_private_names(path: Path) -> None:
    private = [
        (module, name)
        for module, names in _imports(path)
        for name in names
        if name.startswith("_") and name != "__future__"
    ]
    assert private == [], path.name


@pytest.mark.parametrize("path", PANELS, ids=lambda p: p.name)
def test_panels_never_import_the_app(path: Path) -> None:
    for module, names in _imports(path):
        assert module not in (".app", "ftws.app"), path.name
        assert not (module == "." and "app" in names), path.name


@pytest.mark.parametrize("path", PANELS, ids=lambda p: p.name)
def test_panels_touch_no_private_member_of_their_session(path: Path) -> None:
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Attribute) and node.attr.startswith("_"):
            owner = node.value
            # self.session._x or session._x
            name = owner.attr if isinstance(owner, ast.Attribute) else getattr(owner, "id", "")
            assert name != "session", f"{path.name}:{node.lineno} uses session.{node.attr}"
