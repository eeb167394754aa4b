"""The ``flamespec`` command: subcommands db, lines, partition, spectrum, color, render, compile.

Every subcommand prints a readable table by default and one JSON document with ``--json``.  Errors print
one line ``flamespec: error: ...`` on stderr and exit with status 2 (bad input) or 1 (other failure);
nothing is half-written.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from flamespec import __version__
from flamespec.errors import FlamespecError

_COMMANDS = ("db", "lines", "partition", "spectrum", "color", "render", "compile")


def build_parser(commands=_COMMANDS) -> argparse.ArgumentParser:
    """The argument parser with the given subcommands (all by default; ``main`` registers only the one that is run,
    so ``flamespec lines`` does not import the renderer)."""
    parser = argparse.ArgumentParser(
        prog="flamespec",
        description="Spectroscopy data and physically based flame rendering (after Pegoraro & Parker 2006). "
                    "Wavelengths on the command line are in nm, wavenumbers in cm-1, temperatures in K, "
                    "pressures in atm; everything inside is SI.",
    )
    parser.add_argument("--version", action="version", version=f"flamespec {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in commands:
        module = importlib.import_module(f"flamespec.cli.cmd_{name}")
        module.register(sub)
    return parser


def _interrupted(exc: BaseException) -> bool:
    """Whether a KeyboardInterrupt is among the exceptions chained to ``exc``."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False


def one_line(message: str) -> str:
    """The message on one line: control characters a user typed (a newline in a species name) shown escaped."""
    return "".join(ch if ch.isprintable() else repr(ch)[1:-1] for ch in message)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    chosen = [a for a in argv[:1] if a in _COMMANDS]
    parser = build_parser(chosen or _COMMANDS)
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except (FlamespecError, FileNotFoundError, IsADirectoryError, NotADirectoryError, PermissionError) as exc:
        print(f"flamespec: error: {one_line(str(exc))}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("flamespec: interrupted", file=sys.stderr)
        return 130
    except SystemError as exc:
        # Ctrl-C while a compiled (numba) kernel runs surfaces as "CPUDispatcher(...) returned a result with an
        # exception set", chained to the KeyboardInterrupt: the same interruption, reported the same way
        if _interrupted(exc):
            print("flamespec: interrupted", file=sys.stderr)
            return 130
        raise
    except BrokenPipeError:
        return 0
    except OSError as exc:
        # the system failed under a valid request (disk full, I/O error): one line, status 1, no traceback; the
        # atomic writes have already removed their temporary files
        print(one_line(f"flamespec: error: {exc.strerror or exc}" + (f": {exc.filename}" if exc.filename else "")),
              file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
