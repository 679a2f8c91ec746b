"""The sampled plant (x1d), (x2d), generated from ``certify.derivations.timing``.

``plant_functions()`` returns numba-compiled ``x1_next(x1_prev, x2_prev, a_k, d_k, Tc)``
and ``x2_next(x2_prev, u_prev, Tc)``; the engine inlines them into its step loop.
"""
from __future__ import annotations

from functools import lru_cache


@lru_cache(maxsize=None)
def plant_source() -> tuple:
    """The plain-Python generated update functions (exact on Fractions, float on floats)."""
    from certify.codegen import derived_function

    def build(which):
        def build_it():
            from certify.derivations.symbols import Tc, a_k, d_k, u_km1, x1_km1, x2_km1
            from certify.derivations.timing import x1_update, x2_update

            if which == "x1_next":
                return x1_update().result, (x1_km1, x2_km1, a_k, d_k, Tc)
            return x2_update().result, (x2_km1, u_km1, Tc)

        return build_it

    return derived_function("x1_next", build("x1_next")), derived_function("x2_next", build("x2_next"))


@lru_cache(maxsize=None)
def plant_functions() -> tuple:
    """numba-compiled versions of :func:`plant_source`."""
    import numba

    return tuple(numba.njit(inline="always")(fn) for fn in plant_source())
