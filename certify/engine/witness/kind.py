"""The switching-witness kind as a :class:`certify.engine.kind.Kind` (adapter only): the one refutation path.

A product of endpoint matrices A(rho_L)^n1 A(rho_U)^n2 ... whose spectral radius is proved > 1 in ball
arithmetic (:func:`certify.engine.witness.refutation.refute_structured`) shows a diverging switching sequence,
so no Lyapunov function of any class exists on the interval.  It refutes or says nothing: it never certifies,
and it writes no certificate file (the witness is part of a refuted result's JSON).
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from certify.display import install
from certify.engine.kind import Kind
from certify.engine.protocol import Result, Search
from certify.verdict import Verdict

#: seconds of one witness search when the caller gives none (the class ladder's refutation uses the same)
DEFAULT_SECONDS = 5.0


def refute(system: Any, lo: Fraction, hi: Fraction, options: Mapping[str, Any]) -> Result:
    """REFUTED with the proved witness, else INCONCLUSIVE (no witness found refutes nothing)."""
    from certify.engine.witness.block_search import SearchBudget  # deferred: off the verify path
    from certify.engine.witness.refutation import refute_structured

    seconds = float(options.get("seconds", DEFAULT_SECONDS))
    start = time.perf_counter()
    witness = refute_structured(system, lo, hi, SearchBudget(seconds=seconds))
    search = Search(solver="ball arithmetic (python-flint)", seconds=time.perf_counter() - start)
    if witness is None:
        return Result(
            "witness",
            Verdict.INCONCLUSIVE,
            (lo, hi),
            search=search,
            reason=f"no endpoint switching product with spectral radius > 1 found in {seconds:g} s",
        )
    return Result(
        "witness",
        Verdict.REFUTED,
        (lo, hi),
        search=search,
        reason="an endpoint switching product has spectral radius > 1 (proved in ball arithmetic)",
        refutation={**witness.to_json(), "kind": "switching"},
    )


def show() -> None:
    """The one repr (certify.display) for a proved witness."""
    from certify.engine.witness.structured import StructuredWitness  # deferred: off the verify path

    install(StructuredWitness)


KIND = Kind(
    name="witness",
    title="structured switching witness: an endpoint product with spectral radius > 1 (refutes every class)",
    schema="",
    solve=refute,
    show=show,
)

__all__ = ["DEFAULT_SECONDS", "KIND", "refute", "show"]
