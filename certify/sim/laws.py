"""The control laws, generated from the derivations (never retyped):

* expert (up) from ``factorization.expert_action``: u(e, x2, d, a, k1, k2);
* student (studentlaw, before saturation) from ``factorization.structured_action``:
  u(e, dx1, x2, x2_prev, alpha, k1, k2);
* observer from ``observer_sampled.step_expressions``:
  p_k(p_prev, x2_prev, dhat_prev, Tc), dhat_k(x1, p, L), u(e, dhat, x2, k1, k2).

``law_source()`` gives plain Python (exact on Fractions); ``law_functions()`` the
numba-compiled versions the engine calls.
"""
from __future__ import annotations

from functools import lru_cache


@lru_cache(maxsize=None)
def law_source() -> dict:
    from certify.codegen import derived_function

    def law(which):
        def build():
            from certify.derivations import observer_sampled as obs
            from certify.derivations.factorization import expert_action, structured_action
            from certify.derivations.symbols import Tc, a_k, alpha_hat, d_k, dx1_k, e_k, k1, k2, x1_k, x2_k, x2_km1

            if which == "expert_u":
                return expert_action(e_k, x2_k, d_k, a_k), (e_k, x2_k, d_k, a_k, k1, k2)
            if which == "student_u":
                return structured_action(e_k, dx1_k, x2_k, x2_km1, alpha_hat), (e_k, dx1_k, x2_k, x2_km1, alpha_hat, k1, k2)
            p_expr, dhat_expr, u_obs = obs.step_expressions()
            return {
                "observer_p": (p_expr, (obs.p_km1, x2_km1, obs.dhat_km1, Tc)),
                "observer_dhat": (dhat_expr, (x1_k, obs.p_k, obs.L)),
                "observer_u": (u_obs, (e_k, obs.dhat_k, x2_k, k1, k2)),
            }[which]

        return derived_function(which, build)

    return {
        "expert": law("expert_u"),
        "student": law("student_u"),
        "observer_p": law("observer_p"),
        "observer_dhat": law("observer_dhat"),
        "observer_u": law("observer_u"),
    }


@lru_cache(maxsize=None)
def law_functions() -> dict:
    import numba

    return {name: numba.njit(inline="always")(fn) for name, fn in law_source().items()}
