"""What the command line's commands share on the terminal: the result, a progress bar."""

from __future__ import annotations

import os
import sys
from typing import TextIO

__all__ = ["ProgressBar", "print_result"]


def print_result(text: str) -> int:
    """Print a command's result: 0, or 1 when stdout could not take it.

    A reader that closed the pipe (``| head``) or a stdout that fails (a full disk: one
    line on stderr says why) gives 1. A closed pipe ends quietly: stdout is pointed at
    the null device so that Python's flush at exit raises nothing either.
    """
    try:
        print(text, flush=True)
    except BrokenPipeError:  # the reader went away: end quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except OSError as exc:  # e.g. a full disk: one line, not a traceback
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        print(f"motioncone: cannot write the output: {exc.strerror or exc}", file=sys.stderr)
        return 1
    return 0


class ProgressBar:
    r"""``prefix[#####.....] suffix`` on one line of a stream, redrawn only when it changes.

    Parameters
    ----------
    stream : file-like
        Where to draw (``sys.stderr``).
    prefix : str, optional
        Text before the bar.
    width : int, optional
        Characters of the bar (default 30).

    Examples
    --------
    >>> import io
    >>> out = io.StringIO()
    >>> bar = ProgressBar(out, "pushing ", width=4)
    >>> bar.draw(1, 2, " 50%"); bar.draw(1, 2, " 50%"); bar.close()
    >>> out.getvalue()
    '\rpushing [##..]  50%\n'
    """

    def __init__(self, stream: TextIO, prefix: str = "", width: int = 30) -> None:
        self.stream, self.prefix, self.width = stream, prefix, width
        self.line: str | None = None

    def draw(self, done: int, total: int, suffix: str) -> None:
        """Show ``done`` of ``total`` (integers) filled, then ``suffix``."""
        filled = self.width * done // max(total, 1)
        line = f"\r{self.prefix}[{'#' * filled}{'.' * (self.width - filled)}] {suffix}"
        if line != self.line:
            self.line = line
            self.stream.write(line)
            self.stream.flush()

    def close(self) -> None:
        """End the line (when anything was drawn)."""
        if self.line is not None:
            self.stream.write("\n")
            self.stream.flush()
            self.line = None
