"""A spawned helper process that answers messages on a pipe, one at a time.

The GUI runs pure-Python work that would hold the GIL against the session's
own threads in processes of their own: the task's check
(:class:`ftws.gui.task_worker.TaskChecker`) and a second lane of frames
(:class:`ftws.gui.frame_process.FrameProcess`). :class:`ChildProcess` is what
they share: the process starts when first needed (or at once in the background
with :meth:`ChildProcess.start_soon`) and again after it died; :meth:`call`
sends one message and waits for its reply; :meth:`close` ends it, a call in
progress included.

The process runs ``body(conn)``, a module-level function (the process is
spawned: fork is unsafe in a threaded server) that answers each message it
receives with one reply (``for message in messages(conn)``) and returns when
it receives ``None`` or the pipe closes.
"""

from __future__ import annotations

import multiprocessing
import threading
from collections.abc import Callable, Iterator
from typing import Any

__all__ = ["ChildDied", "ChildProcess", "echo_body", "messages"]

#: Seconds a closing process gets to exit before it is killed.
_EXIT_WAIT_S = 1.0

#: The first message of a started process: its imports are done.
_HELLO = "ready"


class ChildDied(RuntimeError):
    """The process ended before it replied (it is started again on the next call)."""


def _child_main(body: Callable[[Any], None], prepare: Callable[[], None] | None, conn: Any) -> None:
    """Body of every child process: ``prepare()``, say hello, then run ``body``."""
    if prepare is not None:
        prepare()
    conn.send(_HELLO)
    body(conn)


def messages(conn: Any) -> Iterator[Any]:
    """The messages a process body receives, until ``None`` or the pipe closes."""
    while True:
        try:
            message = conn.recv()
        except (EOFError, OSError):
            return
        if message is None:
            return
        yield message


def echo_body(conn: Any) -> None:
    """A process body that replies with each message it receives (for examples and tests)."""
    for message in messages(conn):
        conn.send(message)


class ChildProcess:
    """A spawned process running ``body``, called one message at a time.

    Parameters
    ----------
    body : callable(conn)
        Module-level function run in the process: receive a message, send one
        reply, until ``None`` or end of file.
    name : str
        Name of the process.
    label : str, optional
        What the process does, for messages ("the {label} process stopped
        unexpectedly"); ``name`` by default.
    prepare : callable, optional
        Module-level function the process runs once before it is ready (e.g.
        imports its first message would otherwise wait for).

    Attributes
    ----------
    generation : int
        Processes started so far: a caller that keeps state in the process
        (e.g. the task it checks) sends it again when this changed.

    Examples
    --------
    >>> child = ChildProcess(echo_body, "ftws-echo")
    >>> child.call("hello"), child.generation
    ('hello', 1)
    >>> child.close()
    """

    def __init__(
        self,
        body: Callable[[Any], None],
        name: str,
        label: str | None = None,
        prepare: Callable[[], None] | None = None,
    ) -> None:
        self._body = body
        self._prepare = prepare
        self._name = name
        self._label = name if label is None else label
        self._ctx = multiprocessing.get_context("spawn")
        self._lock = threading.Lock()  # the process and its pipe; held during a call
        self._process: Any = None
        self._conn: Any = None
        self._started = threading.Event()  # the process said hello
        self._closed = False
        self.generation = 0

    @property
    def running(self) -> bool:
        """Whether the process is alive."""
        process = self._process
        return process is not None and process.is_alive()

    def ready(self) -> bool:
        """Whether a call would start at once: the process is up and no call is in progress."""
        return self._started.is_set() and not self._lock.locked() and self.running

    def start(self) -> int:
        """Start the process now if it is not running (blocking); return :attr:`generation`.

        Raises
        ------
        ChildDied
            The process ended while starting.
        RuntimeError
            After :meth:`close`.
        """
        with self._lock:
            if self._closed:
                raise RuntimeError(f"the {self._label} process is closed")
            self._connection()
            return self.generation

    def start_soon(self) -> None:
        """Start the process in the background (returns at once); :meth:`ready` tells when."""

        def start() -> None:
            with self._lock:
                if not self._closed:
                    try:
                        self._connection()
                    except Exception:  # noqa: BLE001 - closed while starting, or cannot start
                        pass  # (e.g. spawn refused): the next call says so

        threading.Thread(target=start, name=f"{self._name}-start", daemon=True).start()

    def call(self, message: Any) -> Any:
        """Send ``message`` and return the process's reply.

        Raises
        ------
        ChildDied
            The process ended before replying (the next call starts a new one).
        RuntimeError
            After :meth:`close`.
        Exception
            Whatever pickling ``message`` raised (nothing was sent then).
        """
        with self._lock:
            if self._closed:
                raise RuntimeError(f"the {self._label} process is closed")
            conn = self._connection()
            try:
                conn.send(message)
                return conn.recv()
            except (EOFError, OSError):
                code = self._exit_code()
                self._stop()
                raise ChildDied(
                    f"the {self._label} process stopped unexpectedly (exit code {code})"
                ) from None

    def _connection(self) -> Any:
        """The pipe to a process that said hello, started if needed (under ``_lock``)."""
        if self._process is None or not self._process.is_alive():
            self._stop()
            parent, child = self._ctx.Pipe()
            self._process = self._ctx.Process(
                target=_child_main,
                args=(self._body, self._prepare, child),
                name=self._name,
                daemon=True,
            )
            self._process.start()
            child.close()
            self._conn = parent
            self.generation += 1
            try:
                parent.recv()  # the hello: imports done
            except (EOFError, OSError):
                code = self._exit_code()
                self._stop()
                raise ChildDied(
                    f"the {self._label} process stopped while starting (exit code {code})"
                ) from None
            self._started.set()
        return self._conn

    def _exit_code(self) -> int | None:
        """The exit code of a process whose pipe broke (``None`` if it is still running)."""
        process = self._process
        if process is None:
            return None
        process.join(_EXIT_WAIT_S)
        return process.exitcode

    def _stop(self) -> None:
        """End the process (under ``_lock``)."""
        self._started.clear()
        process, conn = self._process, self._conn
        self._process = self._conn = None
        if conn is not None:
            try:
                conn.send(None)
            except (OSError, ValueError):
                pass
        if process is not None:
            process.join(_EXIT_WAIT_S)
            if process.is_alive():
                process.kill()
                process.join(_EXIT_WAIT_S)
        if conn is not None:
            conn.close()

    def close(self) -> None:
        """End the process; a call in progress raises :class:`ChildDied` at once."""
        self._closed = True
        process = self._process  # read without the lock: a call may hold it, waiting
        if process is not None and process.is_alive():
            process.kill()  # the waiting thread then gets EOF and lets go of the lock
        with self._lock:
            self._stop()
