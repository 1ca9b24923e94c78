"""Fixtures shared by the GUI wiring tests: a real viser server without a browser."""

from __future__ import annotations

import socket
from collections.abc import Iterator

import pytest


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def session() -> Iterator[object]:
    """A :class:`ftws.app.Session` on the server's own GUI and scene, showing Fig. 1."""
    import viser

    from ftws import gui as gs
    from ftws.app import Session

    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    s = Session(server, gs.PRESETS["Fig. 1"])
    try:
        assert s.worker.wait_idle(30.0)
        yield s
    finally:
        s.close()
        server.stop()
