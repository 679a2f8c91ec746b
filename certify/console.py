"""Progress and logging on stderr, so stdout stays clean for tables and JSON.

On a terminal :func:`progress` draws one updating bar; otherwise (CI, pipes,
files) it prints a plain line about every tenth of the work.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterable, Iterator, Sized
from typing import TypeVar

T = TypeVar("T")


def log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def progress(items: Iterable[T], total: int | None = None, desc: str = "", enabled: bool = True) -> Iterator[T]:
    """Yield ``items`` while reporting progress on stderr."""
    if total is None and isinstance(items, Sized):
        try:
            total = len(items)
        except TypeError:
            total = None
    if not enabled:
        yield from items
        return
    tty = sys.stderr.isatty()
    start = last = time.monotonic()
    step = max(1, (total or 10) // 10)
    done = 0
    for item in items:
        yield item
        done += 1  # noqa: SIM113 - counts what was yielded, also when len(items) is unknown
        now = time.monotonic()
        elapsed = now - start
        if tty:
            if total:
                filled = int(30 * done / total)
                bar = "#" * filled + "-" * (30 - filled)
                eta = elapsed / done * (total - done)
                sys.stderr.write(f"\r{desc} [{bar}] {done}/{total} {elapsed:5.1f}s eta {eta:5.1f}s")
            else:
                sys.stderr.write(f"\r{desc} {done} {elapsed:5.1f}s")
            sys.stderr.flush()
        elif done % step == 0 or done == total or now - last >= 5.0:  # every tenth, and at least every 5 s
            last = now
            of = f"/{total}" if total else ""
            eta_text = f", eta {elapsed / done * (total - done):.0f}s" if total and done < total else ""
            log(f"{desc}: {done}{of} ({elapsed:.1f}s{eta_text})")
    if tty:
        sys.stderr.write("\n")
        sys.stderr.flush()
