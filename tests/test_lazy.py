"""tests/_lazy.py's ``Lazy``: computed once, on first use, and never by pytest's probes during collection."""

import pytest
from _lazy import Lazy


def test_the_value_is_computed_once_on_first_use():
    calls = []
    lazy = Lazy(lambda: calls.append(1) or (3, 1, 2))
    assert calls == []
    assert len(lazy) == 3 and lazy[0] == 3 and list(lazy) == [3, 1, 2] and lazy.count(1) == 1
    assert calls == [1]
    assert Lazy(lambda: abs)(-2) == 2


def test_private_names_do_not_compute_the_value():
    def explode():
        raise AssertionError("computed during collection")

    lazy = Lazy(explode)
    # what pytest's collection asks of every module attribute
    for name in ("__test__", "__wrapped__", "__bases__", "_mock_name"):
        assert getattr(lazy, name, None) is None
    with pytest.raises(AssertionError, match="computed during collection"):
        getattr(lazy, "anything")  # noqa: B009 - a public name computes it
