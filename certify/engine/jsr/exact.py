"""The exact joint spectral radius by an invariant polytope (Guglielmi-Protasov), as a checked certificate.

1. candidate spectrum-maximising products ranked by rho(Pi)^(1/k) (:mod:`certify.engine.jsr.smp`);
2. for the best, lambda = rho(Pi)^(1/k) as an algebraic number and Pi's leading eigenvectors over Q(lambda)
   (:mod:`certify.engine.jsr.leading`; a complex leading eigenvalue ends here);
3. the invariant-polytope iteration for {A_i / lambda} from those eigenvectors and their cyclic images
   (:mod:`certify.engine.polytope.growth`); if it does not close and other products share the growth rate
   exactly, again from all their cycles, scaled against each other
   (:mod:`certify.engine.polytope.balancing`);
4. the closed polytope becomes a ``certify.jsr_polytope/1`` certificate, checked by
   :func:`certify.engine.jsr.polytope_check.check_jsr_polytope`: only a valid check is an exact value.

Every step before 4 is a search; a failure says which step stopped and why.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from certify.engine.jsr.leading import Leading, leading, same_value
from certify.engine.jsr.matrix_set import MatrixSet
from certify.engine.jsr.polytope_certificate import JsrPolytopeCertificate
from certify.engine.jsr.polytope_check import JsrPolytopeVerification, check_jsr_polytope
from certify.engine.jsr.smp import Candidate, Word, candidates, ties
from certify.engine.linalg import Matrix, to_float
from certify.engine.polytope.balancing import balance
from certify.engine.polytope.field import NumberField, Vector
from certify.engine.polytope.growth import Growth, GrowthLimits, grow_invariant_polytope
from certify.engine.polytope.membership import float_vector
from certify.engine.witness.block_search import Pattern

#: vertex cap of one polytope iteration
MAX_VERTICES = 400
#: other products of the same growth whose cycles are added in the second attempt (shortest first)
MAX_TIES = 6
#: vertex cap of the first attempt when other products tie with the best
TIED_FIRST_VERTICES = 60
#: share of the budget the first attempt (the best product's cycle alone) may use
FIRST_SHARE = 0.5


@dataclass(frozen=True)
class ExactJsr:
    """The outcome: a certificate and its exact verification, or the reason there is none."""

    certificate: JsrPolytopeCertificate | None
    verification: JsrPolytopeVerification | None
    reason: str
    candidate: Candidate | None
    seconds: float

    @property
    def proved(self) -> bool:
        return self.verification is not None and self.verification.valid is True

    def to_json(self) -> dict[str, Any]:
        v = self.verification
        return {
            "proved": self.proved,
            "reason": self.reason,
            "candidate": None
            if self.candidate is None
            else {"product": list(self.candidate.word), "growth_float": self.candidate.growth},
            "verification": None if v is None else v.to_json(),
            "certificate_sha256": None if self.certificate is None else self.certificate.sha256(),
            "seconds": self.seconds,
        }


def cycle(field: NumberField, matrices: Sequence[Matrix], word: Word, v: Vector) -> list[Vector]:
    """v and its images along the word, each divided by lambda: v, A_{w_1} v / lambda, ... (k vectors)."""
    inverse = field.inverse(field.generator)
    if inverse is None:  # lambda is a root of an irreducible q with q(0) != 0: a unit
        raise ArithmeticError("the eigenvalue has no inverse in its field")
    out = [v]
    for i in word[:-1]:
        out.append(field.times(inverse, field.image(matrices[i], out[-1])))
    return out


def _tie_cycles(
    matrices: Sequence[Matrix], ranked: Sequence[Candidate], lead: Leading, deadline: float | None = None
) -> list[list[Vector]]:
    """Cycles of the other products whose growth equals lambda exactly (at most MAX_TIES products, shortest first)."""
    others = sorted(ties(ranked)[1:], key=lambda c: (c.length, c.word))[:MAX_TIES]
    return [
        cycle(lead.field, matrices, c.word, v)
        for c in others
        for _, v in same_value(matrices, c.word, lead.field, deadline)
    ]


def _balanced_start(
    matrices: Sequence[Matrix], lead: Leading, cycles: list[list[Vector]], deadline: float
) -> tuple[list[Vector], list[Fraction]] | None:
    field = lead.field
    lam = field.root.to_float()
    normalised = [to_float(A) / lam for A in matrices]
    floats = [np.column_stack([float_vector(field, v) for v in c]) for c in cycles]
    scales = balance(normalised, floats, deadline)
    if scales is None:
        return None
    start = [field.times(field.rational(s), v) for s, c in zip(scales, cycles) for v in c]
    return start, scales


def _grow(
    matrices: Sequence[Matrix],
    lead: Leading,
    start: Sequence[Vector],
    deadline: float,
    max_vertices: int = MAX_VERTICES,
) -> Growth:
    limits = GrowthLimits(max_vertices=max_vertices, deadline=deadline)
    return grow_invariant_polytope(matrices, lead.field, lead.field.generator, start, limits)


def _attempts(
    matrices: Sequence[Matrix], ranked: Sequence[Candidate], lead: Leading, began: float, seconds: float
) -> tuple[Growth, dict[str, Any]]:
    """The best product's cycles alone, then with the exactly tied products' cycles balanced.

    With tied products the first attempt is cut short (TIED_FIRST_VERTICES): its orbit then tends to the other
    cycles without ever reaching them, which only the balanced second attempt resolves.
    """
    own = [cycle(lead.field, matrices, lead.word, v) for v in lead.eigenvectors]
    tied = _tie_cycles(matrices, ranked, lead, began + seconds)
    cap = TIED_FIRST_VERTICES if tied else MAX_VERTICES
    growth = _grow(matrices, lead, [v for c in own for v in c], began + FIRST_SHARE * seconds, cap)
    info: dict[str, Any] = {"attempts": 1, "first": growth.reason or "closed"}
    if growth.closed or not tied:
        return growth, info
    balanced = _balanced_start(matrices, lead, own + tied, began + seconds)
    if balanced is None:
        return Growth(None, None, growth.vertices, "the tied products' cycles cannot be balanced"), info
    start, scales = balanced
    info.update(attempts=2, tied_cycles=len(tied), scales=[str(s) for s in scales])
    return _grow(matrices, lead, start, began + seconds), info


def exact_jsr(matrices: MatrixSet, extra: Iterable[Pattern] = (), seconds: float = 20.0) -> ExactJsr:
    """Try to prove JSR = rho(Pi)^(1/k) for the best candidate product within ``seconds`` (see the module docstring)."""
    began = time.perf_counter()

    def elapsed() -> float:
        return time.perf_counter() - began

    ranked = candidates(matrices, extra)
    if not ranked or not ranked[0].growth > 0:
        return ExactJsr(None, None, "every product found has spectral radius 0", None, elapsed())
    top = ranked[0]
    if not math.isfinite(top.growth):
        return ExactJsr(None, None, "the products grow beyond the float range of the candidate search", top, elapsed())
    lead, why = leading(matrices.matrices, top.word, top.growth, deadline=began + seconds)
    if lead is None:
        return ExactJsr(None, None, why, top, elapsed())
    growth, info = _attempts(matrices.matrices, ranked, lead, began, seconds)
    if growth.norm is None or growth.coefficients is None:  # not closed
        return ExactJsr(None, None, f"the invariant polytope did not close: {growth.reason}", top, elapsed())
    cert = JsrPolytopeCertificate(
        matrices.matrices,
        lead.root,
        lead.word,
        lead.sign,
        growth.norm.vertices,
        growth.norm.basis,
        growth.coefficients,
        meta={"search": {"candidate_growth_float": top.growth, "vertices": growth.vertices, **info}},
    )
    verification = check_jsr_polytope(cert)
    reason = "" if verification.valid else "the certificate failed its exact check: " + "; ".join(verification.reasons)
    return ExactJsr(cert, verification, reason, top, elapsed())


__all__ = ["FIRST_SHARE", "MAX_TIES", "MAX_VERTICES", "ExactJsr", "cycle", "exact_jsr"]
