"""A module constant of a test file computed on its first use, not when the file is imported.

Every pytest worker imports every test module to collect it, but runs only some of them: a constant that costs a
second (a derivation, a compiled expression) would be paid by both workers of ``make test`` and by any run that
selects other tests.  ``Lazy(make)`` stands for ``make()``: public attribute access, calls, indexing, iteration
and ``len`` go to the value, computed once.  A private name (pytest's collection asks every module attribute for
``__test__``, ``__wrapped__``, ...) is not looked up on the value, so collection never computes it."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from functools import cached_property
from typing import Any


class Lazy:
    def __init__(self, make: Callable[[], Any]):
        self._make = make

    @cached_property
    def value(self) -> Any:
        return self._make()

    def __getattr__(self, name: str) -> Any:  # only for names Lazy itself does not have
        # a private name never computes the value (see the module docstring); "value" here means make() failed
        if name.startswith("_") or name == "value":
            raise AttributeError(f"Lazy: no attribute {name!r} before its value is computed")
        return getattr(self.value, name)

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return self.value(*args, **kwargs)

    def __getitem__(self, index: Any) -> Any:
        return self.value[index]

    def __iter__(self) -> Iterator[Any]:
        return iter(self.value)

    def __len__(self) -> int:
        return len(self.value)
