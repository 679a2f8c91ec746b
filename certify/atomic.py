"""Atomic output: nothing half-written.

Reports, model folders, datasets and CSVs are built in a temporary sibling and
moved into place only when complete, so an error or an interrupt leaves either
the old output or none, never a torn one.
"""
from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path
from typing import Iterator

from certify.errors import ParameterError


def _umask_mode(mode: int) -> int:
    # mkdtemp/mkstemp create 0700/0600 entries; a report handed to a reviewer gets the usual mode.
    umask = os.umask(0)
    os.umask(umask)
    return mode & ~umask


def check_output_dir(target: Path, flag: str) -> Path:
    """Fail fast (ParameterError, exit 2) unless ``target`` can be created or replaced; returns its parent."""
    parent = target.resolve().parent
    if target.exists() and not target.is_dir():
        raise ParameterError(f"{flag} {target} exists and is not a directory")
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ParameterError(f"{flag} {target} cannot be created: {exc.strerror}") from None
    if not os.access(parent, os.W_OK):
        raise ParameterError(f"{flag} {target} is not writable")
    return parent


@contextlib.contextmanager
def atomic_dir(target: str | os.PathLike, flag: str = "--out") -> Iterator[Path]:
    """Yield a temporary folder; on success it replaces ``target`` whole."""
    target = Path(target)
    parent = check_output_dir(target, flag)
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-", dir=parent))
    except OSError as exc:
        raise ParameterError(f"{flag} {target} is not writable: {exc.strerror}") from None
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    os.chmod(tmp, _umask_mode(0o777))
    old = None
    if target.exists():
        old = parent / f".{target.name}.old-{os.getpid()}"
        os.replace(target, old)
    os.replace(tmp, target)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def atomic_write_text(path: str | os.PathLike, text: str, flag: str = "--out") -> None:
    """Write ``text`` to ``path`` through a temporary file and an atomic rename."""
    path = Path(path)
    parent = check_output_dir(path, flag) if not path.parent.exists() else path.resolve().parent
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=parent)
    except OSError as exc:
        raise ParameterError(f"{flag} {path} is not writable: {exc.strerror}") from None
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.chmod(tmp, _umask_mode(0o666))
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
