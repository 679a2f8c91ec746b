"""Observer (DOB) stability map: the exact sampled closed-loop matrix M(a, L) of
(dobcontrol), (dob) for constant a, d, its spectral radius over an (a, L) grid
and the stability boundary L*(a).

M comes from ``certify.derivations.observer_sampled`` (label ``dobloop``) through
``certify.codegen`` (the simulator uses the same derivation).  Schur stability
is decided exactly: the Jury conditions of the monic characteristic polynomial
z^3 + c2 z^2 + c1 z + c0 of M on ``Fraction`` entries,

    p(1) > 0,  -p(-1) > 0,  |c0| < 1,  |c0^2 - 1| > |c0 c2 - c1|,

so a verdict never depends on an eigenvalue solver; the float spectral radius is
reported alongside for maps and plots.  L*(a) is located by exact bisection on L.

The paper's claim (Section 7): L = 20000 diverges for every tested a < 1 and
stays stable for every tested a >= 1; L = 19000 is stable everywhere.  Exactly
at a = 1, L = 20000 = 2/Tc the estimation-error mode x1 - p decouples with
eigenvalue 1 - Tc L = -1: M is *marginally* stable (spectral radius exactly 1,
simple eigenvalue -1), which is why the simulation stays bounded there;
:func:`check_paper_claim` reports that case as marginal, not as strictly stable.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from certify import derived
from certify.engine.system import PAPER_GAINS
from certify.errors import ParameterError
from certify.numbers import parse_exact, positive


def boundary_closed_form(a, k1=PAPER_GAINS["k1"], k2=PAPER_GAINS["k2"], Tc=PAPER_GAINS["Tc"]) -> Fraction:
    """The L at which the sampled DOB loop has an eigenvalue at z = -1, exactly (derived by sympy):

    L_-1(a) = 2 (Tc^2 a k1 k2 - 2 Tc k2 + 4) / (Tc (Tc^2 a k1 k2 - 2 Tc a k2 + 4)),

    which is 2/Tc at a = 1 and about 2/Tc + k2 (a - 1) at the paper's gains.  Whether
    stability is actually lost there is checked by :func:`boundary` (exact Jury
    bisection), not assumed.
    """
    return Fraction(
        derived.observer_L_minus_1(*(positive(v, n) for v, n in ((a, "a"), (k1, "k1"), (k2, "k2"), (Tc, "Tc"))))
    )


def matrix(a, L, k1=PAPER_GAINS["k1"], k2=PAPER_GAINS["k2"], Tc=PAPER_GAINS["Tc"]) -> np.ndarray:
    """M(a, L) in floating point (3x3)."""
    return np.array(derived.observer_M(float(a), float(L), float(k1), float(k2), float(Tc)), dtype=float).reshape(3, 3)


def matrix_exact(a, L, k1=PAPER_GAINS["k1"], k2=PAPER_GAINS["k2"], Tc=PAPER_GAINS["Tc"]) -> tuple:
    """M(a, L) with exact rational entries (decimal strings are read exactly)."""
    vals = derived.observer_M(*(positive(v, n) for v, n in ((a, "a"), (L, "L"), (k1, "k1"), (k2, "k2"), (Tc, "Tc"))))
    vals = tuple(Fraction(v) for v in vals)
    return tuple(vals[3 * i : 3 * i + 3] for i in range(3))


def spectral_radius(a, L, k1=PAPER_GAINS["k1"], k2=PAPER_GAINS["k2"], Tc=PAPER_GAINS["Tc"]) -> float:
    return float(np.max(np.abs(np.linalg.eigvals(matrix(a, L, k1, k2, Tc)))))


def jury(a, L, k1=PAPER_GAINS["k1"], k2=PAPER_GAINS["k2"], Tc=PAPER_GAINS["Tc"]) -> tuple[bool, bool]:
    """(strictly Schur stable, marginal) from the exact Jury conditions.

    ``marginal`` is True when every strict inequality but p(-1) or p(1) holds with
    equality there (a root exactly on the unit circle at -1 or +1).
    """
    c2, c1, c0 = (
        Fraction(c)
        for c in derived.observer_charpoly(
            *(positive(v, n) for v, n in ((a, "a"), (L, "L"), (k1, "k1"), (k2, "k2"), (Tc, "Tc")))
        )
    )
    p1 = 1 + c2 + c1 + c0
    pm1 = -1 + c2 - c1 + c0
    rest = abs(c0) < 1 and abs(c0 * c0 - 1) > abs(c0 * c2 - c1)
    strict = p1 > 0 and -pm1 > 0 and rest
    marginal = (not strict) and rest and ((p1 == 0 and -pm1 > 0) or (pm1 == 0 and p1 > 0))
    return strict, marginal


def radius_grid(
    a_values: Sequence[float] | np.ndarray,
    L_values: Sequence[float] | np.ndarray,
    k1=PAPER_GAINS["k1"],
    k2=PAPER_GAINS["k2"],
    Tc=PAPER_GAINS["Tc"],
) -> np.ndarray:
    """Spectral radius of M(a, L), shape (len(a_values), len(L_values))."""
    return np.array([[spectral_radius(a, L, k1, k2, Tc) for L in L_values] for a in a_values])


def boundary(
    a, L_lo="1", L_hi="1e6", k1=PAPER_GAINS["k1"], k2=PAPER_GAINS["k2"], Tc=PAPER_GAINS["Tc"], tol="1e-3"
) -> tuple[Fraction, Fraction]:
    """A bracket [L_stable, L_unstable] of width <= tol around L*(a), by exact bisection.

    Requires M(a, L_lo) strictly stable and M(a, L_hi) not; the boundary is the
    first loss of Schur stability found between them.
    """
    lo, hi, width = parse_exact(L_lo, "L_lo"), parse_exact(L_hi, "L_hi"), parse_exact(tol, "tol")
    if not jury(a, lo, k1, k2, Tc)[0]:
        raise ParameterError(f"L_lo: M(a={a}, L={lo}) is not stable; lower the bracket")
    if jury(a, hi, k1, k2, Tc)[0]:
        raise ParameterError(f"L_hi: M(a={a}, L={hi}) is stable; raise the bracket")
    while hi - lo > width:
        mid = (lo + hi) / 2
        # keep the bracket short in digits: round the midpoint to a coarse dyadic
        mid = Fraction(round(mid * 1024), 1024)
        if mid <= lo or mid >= hi:
            break
        if jury(a, mid, k1, k2, Tc)[0]:
            lo = mid
        else:
            hi = mid
    return lo, hi


@dataclass(frozen=True)
class ClaimCheck:
    a_values: tuple
    stable_19000: tuple  # strict Schur stability at L = 19000 per a
    stable_20000: tuple  # strict Schur stability at L = 20000 per a
    marginal_20000: tuple
    radius_20000: tuple
    holds: bool
    summary: str


#: The a values of the paper's observer scan (Section 7), the default a grid of the map.
PAPER_OBSERVER_A: tuple[str, ...] = ("0.1", "0.2", "0.4", "0.5", "0.6", "0.8", "1", "1.2", "1.5", "2")


def check_paper_claim(a_values: Sequence = PAPER_OBSERVER_A) -> ClaimCheck:
    """L = 20000 unstable for every a < 1, stable (or marginal, at a = 1) for a >= 1; L = 19000 stable for all."""
    a_exact = tuple(parse_exact(a, "a") for a in a_values)
    s19 = tuple(jury(a, 19000)[0] for a in a_exact)
    j20 = tuple(jury(a, 20000) for a in a_exact)
    s20 = tuple(s for s, _ in j20)
    m20 = tuple(m for _, m in j20)
    r20 = tuple(spectral_radius(float(a), 20000) for a in a_exact)
    holds = all(s19) and all((not s and not m) if a < 1 else (s or m) for a, s, m in zip(a_exact, s20, m20))
    marg = [str(a) for a, m in zip(a_values, m20) if m]
    summary = (
        f"L=19000 strictly stable for all {len(a_exact)} tested a: {all(s19)}; L=20000 unstable for every a<1: "
        f"{all(not s and not m for a, s, m in zip(a_exact, s20, m20) if a < 1)}; stable for a>=1: "
        f"{all(s or m for a, s, m in zip(a_exact, s20, m20) if a >= 1)}"
        + (f" (marginal, spectral radius exactly 1, at a = {', '.join(marg)})" if marg else "")
    )
    return ClaimCheck(tuple(a_values), s19, s20, m20, r20, holds, summary)


def figure(
    path: Any,
    a_range: tuple[float, float] = (0.05, 2.5),
    L_range: tuple[float, float] = (15000.0, 22000.0),
    n_a: int = 60,
    n_L: int = 80,
    tested: Any = None,
) -> None:
    """Spectral radius of M(a, L) as a heat map near the boundary, with the closed-form boundary
    L*(a) and, optionally, the tested (a, L) points marked stable/unstable."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a_vals = np.linspace(*a_range, n_a)
    L_vals = np.linspace(*L_range, n_L)
    radius = radius_grid(a_vals, L_vals)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    mesh = ax.pcolormesh(a_vals, L_vals, np.log10(radius.T), shading="auto", cmap="coolwarm", vmin=-0.004, vmax=0.004)
    fig.colorbar(mesh, ax=ax, label="log10 spectral radius of M(a, L)")
    fine = np.linspace(*a_range, 200)
    ax.plot(
        fine,
        [float(boundary_closed_form(Fraction(repr(float(a))))) for a in fine],
        "k-",
        lw=1,
        label="L*(a): eigenvalue at -1",
    )
    if tested:
        for a, L in tested:
            if not L_range[0] <= L <= L_range[1]:
                continue
            ok = jury(Fraction(repr(float(a))), Fraction(repr(float(L))))
            ax.plot(a, L, "o" if ok[0] else ("s" if ok[1] else "x"), color="k", ms=4)
    ax.set_xlabel("a")
    ax.set_ylabel("observer gain L")
    ax.set_title("sampled DOB loop (Tc = 1e-4): o stable, x unstable, s marginal")
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
