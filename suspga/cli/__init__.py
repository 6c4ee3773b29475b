"""Command-line interface: the terminal edge of suspga.

- :mod:`~suspga.cli.args`: the grammar (commands, flags, argument types);
- :mod:`~suspga.cli.commands`: one function per command;
- :mod:`~suspga.cli.output`: one way to emit a result (JSON or tables), progress;
- :mod:`~suspga.cli.signals`: graceful SIGINT/SIGTERM during an optimisation.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence
from typing import IO

from suspga.cli.args import build_parser
from suspga.cli.commands import COMMANDS
from suspga.errors import InputError


def main(
    argv: Sequence[str] | None = None, *, out: IO[str] | None = None, err: IO[str] | None = None
) -> int:
    """Runs the CLI; returns the exit status (2 for bad input)."""
    out = out or sys.stdout
    err = err or sys.stderr
    try:
        args = build_parser().parse_args(argv)
        args.argv = list(sys.argv[1:] if argv is None else argv)
        return COMMANDS[args.command](args, out, err)
    except InputError as exc:
        err.write(f"suspga: error: {exc.message}\n")
        return 2
    except KeyboardInterrupt:
        err.write("suspga: interrupted\n")
        return 130
    except BrokenPipeError:  # the reader went away (`suspga report ... | head`): stop quietly
        if out is sys.stdout:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
