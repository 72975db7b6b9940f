"""Progress of ``simulate``, ``run`` and ``study run`` on standard error: a rich bar on a terminal, plain lines
otherwise (logs, pipes, CI), so that standard output stays the command's result."""

from __future__ import annotations

import sys
from types import TracebackType
from typing import Any, TextIO

PLAIN_STEP = 0.1  # plain mode: a line per 10 % of progress (and on every change of state)


class ProgressView:
    """``update(fraction, status)`` as often as wanted; draws with rich on a TTY, else prints when it changed."""

    def __init__(self, label: str, stream: TextIO | None = None, force_terminal: bool | None = None) -> None:
        self.label = label
        self.stream = stream or sys.stderr
        self.terminal = self.stream.isatty() if force_terminal is None else force_terminal
        self._progress: Any = None
        self._task: Any = None
        self._last_plain: tuple[int, str] | None = None

    def __enter__(self) -> ProgressView:
        if self.terminal:
            from rich.console import Console
            from rich.progress import BarColumn, Progress, TaskProgressColumn, TextColumn, TimeElapsedColumn

            console = Console(file=self.stream, force_terminal=True)
            self._progress = Progress(
                TextColumn("{task.description}"),
                BarColumn(),
                TaskProgressColumn(),
                TimeElapsedColumn(),
                TextColumn("{task.fields[status]}"),
                console=console,
                transient=False,
            )
            self._progress.start()
            self._task = self._progress.add_task(self.label, total=1.0, status="")
        return self

    def update(self, fraction: float, status: str = "") -> None:
        fraction = min(max(fraction, 0.0), 1.0)
        if self._progress is not None:
            self._progress.update(self._task, completed=fraction, status=status)
            return
        key = (int(fraction / PLAIN_STEP + 1e-9), status.split(" ", 1)[0])
        if key != self._last_plain:
            self._last_plain = key
            print(f"{self.label}: {100 * fraction:3.0f} %  {status}".rstrip(), file=self.stream, flush=True)

    def __exit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, trace: TracebackType | None
    ) -> None:
        if self._progress is not None:
            self._progress.stop()
