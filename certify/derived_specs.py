"""What ``certify/derived.py`` holds: every derived expression the numerical code evaluates.

The trust base of certify is the installed package.  So the functions compiled
from ``certify.derivations`` are not cached on disk at run time (a cache anyone can
write could change a verdict); they are generated once, shipped as the ordinary
module ``certify/derived.py``, and ``tests/test_derived.py`` proves that module equal,
character for character, to what the derivations generate now.

Regenerate after changing a derivation::

    python -m certify.derived_specs        # rewrites certify/derived.py
    make generate                          # the same

Each spec is (function name, one-line description, build) where ``build()`` returns
(expression or flat tuple of expressions, argument symbols in order).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

import sympy as sp

from certify.codegen import function_source
from certify.derivations import (
    factorization,
    forced,
    iss,
    jury,
    labels,
    observer,
    recursion,
    regimes,
    saturation,
    timing,
)
from certify.derivations import observer_sampled as obs
from certify.derivations.symbols import (
    Tc,
    a,
    a_k,
    alpha_hat,
    d_k,
    dx1_k,
    e_k,
    k1,
    k2,
    rho,
    u_km1,
    x1_k,
    x1_km1,
    x2_k,
    x2_km1,
)


def _observer_charpoly() -> tuple:
    """(c2, c1, c0) of det(z I - M(a, L)) for the sampled DOB loop (monic by construction)."""
    z = sp.Symbol("z")
    coeffs = sp.Poly((z * sp.eye(3) - obs.closed_loop_matrix()).det(), z).all_coeffs()
    if sp.simplify(coeffs[0] - 1) != 0:
        raise AssertionError("characteristic polynomial of the DOB loop is not monic")
    return tuple(coeffs[1:])


def _observer_boundary() -> sp.Expr:
    """The root in L of p(-1) = 0 of the DOB loop (an eigenvalue crossing at z = -1)."""
    z = sp.Symbol("z")
    p_minus_1 = sp.expand((z * sp.eye(3) - obs.closed_loop_matrix()).det().subs(z, -1))
    (root,) = sp.solve(p_minus_1, obs.L)
    return sp.simplify(root)


def _iss_args() -> tuple:
    P = iss.symmetric_P()
    return tuple(P[i, j] for i in range(3) for j in range(i, 3)) + (iss.lambda_min, iss.gamma)


SPECS: tuple[tuple[str, str, Callable[[], tuple]], ...] = (
    (
        "A_d_entries",
        "A_d(rho) of (Ad), row-major 3x3",
        lambda: (tuple(recursion.augmented_matrix().result), (k1, k2, Tc, rho)),
    ),
    (
        "F_entries",
        "F(rho) = (A_d(rho) - I)/Tc of (Ad), row-major 3x3",
        lambda: (tuple(recursion.generator_matrix()), (k1, k2, Tc, rho)),
    ),
    (
        "frozen_jury",
        "the five Jury conditions of A_d(rho) (each > 0 iff Schur), labels charpoly/jury",
        lambda: (jury.frozen_conditions_in_rho(), (k1, k2, Tc, rho)),
    ),
    (
        "cubic_jury",
        "Jury conditions of z^3 + c2 z^2 + c1 z + c0 (each > 0 iff Schur)",
        lambda: (jury.cubic_jury_conditions(), (jury.c2, jury.c1, jury.c0)),
    ),
    (
        "forcing_B",
        "B of (forced): the direction in xi through which the residual g enters",
        lambda: (tuple(forced.forcing_direction()), ()),
    ),
    (
        "g_of_residuals",
        "g of (g): the forcing of (forced) by derivative error nu and action error eps_u",
        lambda: (forced.forcing_magnitude(), (Tc, k2, rho, forced.nu, a, forced.eps_u)),
    ),
    (
        "iss_gain_squared",
        "K^2 = B^T P B / (lambda_min(P) (1 - gamma)^2) of (iss); P by its upper triangle",
        lambda: (iss.iss_gain_squared(), _iss_args()),
    ),
    ("x1_next", "x1_k of (x1d)", lambda: (timing.x1_update().result, (x1_km1, x2_km1, a_k, d_k, Tc))),
    ("x2_next", "x2_k of (x2d)", lambda: (timing.x2_update().result, (x2_km1, u_km1, Tc))),
    (
        "expert_u",
        "the privileged expert action u_p of (x2r)-(up)",
        lambda: (factorization.expert_action(e_k, x2_k, d_k, a_k), (e_k, x2_k, d_k, a_k, k1, k2)),
    ),
    (
        "student_u",
        "the structured student action of (studentlaw), before saturation",
        lambda: (
            factorization.structured_action(e_k, dx1_k, x2_k, x2_km1, alpha_hat),
            (e_k, dx1_k, x2_k, x2_km1, alpha_hat, k1, k2),
        ),
    ),
    (
        "observer_p",
        "p_k of the sampled DOB integrator (dobsampled)",
        lambda: (obs.step_expressions()[0], (obs.p_km1, x2_km1, obs.dhat_km1, Tc)),
    ),
    ("observer_dhat", "dhat_k = L (x1_k - p_k) of (dob)", lambda: (obs.step_expressions()[1], (x1_k, obs.p_k, obs.L))),
    (
        "observer_u",
        "the DOB action of (dobcontrol), before saturation",
        lambda: (obs.step_expressions()[2], (e_k, obs.dhat_k, x2_k, k1, k2)),
    ),
    (
        "observer_M",
        "M(a, L) of the sampled DOB loop (dobloop), row-major 3x3",
        lambda: (tuple(obs.closed_loop_matrix()), (a, obs.L, k1, k2, Tc)),
    ),
    (
        "observer_charpoly",
        "(c2, c1, c0) of det(z I - M(a, L)) of the sampled DOB loop",
        lambda: (_observer_charpoly(), (a, obs.L, k1, k2, Tc)),
    ),
    (
        "observer_L_minus_1",
        "the L at which the DOB loop has an eigenvalue at z = -1",
        lambda: (_observer_boundary(), (a, k1, k2, Tc)),
    ),
    (
        "alpha_u",
        "the action-derived label alpha^u of (alphau)",
        lambda: (labels.action_derived_label().result, (labels.u_p, k2, factorization.q_k, factorization.dx2_k)),
    ),
    (
        "action_per_gain",
        "v of (cornerbound): u = k2 v^T xi, v = c(a alphahat)/a with s = 1/a, affine in (s, alphahat)",
        lambda: (tuple(saturation.action_vector()), (alpha_hat, saturation.s, k1)),
    ),
    (
        "reference_step_direction",
        "the direction in xi of a reference step at rest (reststep), per unit step",
        lambda: (tuple(saturation.reference_step_direction()), ()),
    ),
    (
        "regime_jump_vector",
        "v_k of (jumpdir): xi_k = A_d(rho_{k-1}) xi_{k-1} + v_k at a change of a_k, d_k",
        lambda: (tuple(regimes.jump_vector_in_states()), (Tc, observer.delta_a, observer.delta_d, x2_km1, x2_k)),
    ),
    (
        "regime_jump_direction",
        "h = dv_k/dDelta d of (jumpdir): the direction of a regime change in xi",
        lambda: (tuple(regimes.disturbance_jump_direction()), (Tc,)),
    ),
    (
        "action_jump_direction",
        "the direction of the Tc Delta a u_{k-1} part of v_k of (jumpdir)",
        lambda: (tuple(regimes.action_jump_direction()), ()),
    ),
)

HEADER = '''"""Functions compiled from ``certify.derivations``: GENERATED, do not edit.

Regenerate with ``python -m certify.derived_specs`` (or ``make generate``);
``tests/test_derived.py`` fails whenever this file differs from what the
derivations generate.  Only field arithmetic (+ - * /, integer literals and
``Fraction(p, q)``) appears, so each function is exact on ``Fraction``
arguments, floating point on floats, and compiles under numba when it has no
non-integer rational constant.  This module is part of the installed package:
nothing on disk outside it can change what these functions compute.
"""
from fractions import Fraction
from typing import Any

__all__ = [{names}]
'''


def module_text() -> str:
    """The full text of ``certify/derived.py`` as the current derivations generate it."""
    names = ", ".join(f'"{name}"' for name, _, _ in SPECS)
    parts = [HEADER.format(names=names)]
    for name, description, build in SPECS:
        expr, args = build()
        parts.append("\n" + function_source(expr, args, name, description, annotated=True))
    return "".join(parts)


def target() -> Path:
    return Path(__file__).with_name("derived.py")


def main(argv: list[str] | None = None) -> int:
    text = module_text()
    path = target()
    old = path.read_text(encoding="utf-8") if path.exists() else None
    if old == text:
        print(f"{path.name} is up to date ({len(SPECS)} functions)")
        return 0
    path.write_text(text, encoding="utf-8")
    print(f"{path.name} rewritten ({len(SPECS)} functions)")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
