"""Functions compiled from ``certify.derivations``: GENERATED, do not edit.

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

__all__ = ["A_d_entries", "F_entries", "frozen_jury", "cubic_jury", "forcing_B", "g_of_residuals", "iss_gain_squared", "x1_next", "x2_next", "expert_u", "student_u", "observer_p", "observer_dhat", "observer_u", "observer_M", "observer_charpoly", "observer_L_minus_1", "alpha_u", "action_per_gain", "reference_step_direction", "regime_jump_vector", "regime_jump_direction", "action_jump_direction"]

def A_d_entries(_a0: Any, _a1: Any, _a2: Any, _a3: Any) -> Any:
    'A_d(rho) of (Ad), row-major 3x3; arguments _a0 = k_1, _a1 = k_2, _a2 = T_c, _a3 = rho'
    return (1, -_a2, 0, _a0*_a1*_a2*_a3, -_a1*_a2 + 1, _a1*_a2*(1 - _a3), 0, 1, 0)

def F_entries(_a0: Any, _a1: Any, _a2: Any, _a3: Any) -> Any:
    'F(rho) = (A_d(rho) - I)/Tc of (Ad), row-major 3x3; arguments _a0 = k_1, _a1 = k_2, _a2 = T_c, _a3 = rho'
    return (0, -1, 0, _a0*_a1*_a3, -_a1, _a1*(1 - _a3), 0, 1/_a2, -1/_a2)

def frozen_jury(_a0: Any, _a1: Any, _a2: Any, _a3: Any) -> Any:
    'the five Jury conditions of A_d(rho) (each > 0 iff Schur), labels charpoly/jury; arguments _a0 = k_1, _a1 = k_2, _a2 = T_c, _a3 = rho'
    return (_a0*_a1*_a2**2*_a3, _a0*_a1*_a2**2*_a3 + 2*_a1*_a2*_a3 - 4*_a1*_a2 + 4, _a1*_a2*_a3 - _a1*_a2 + 1, -_a1*_a2*_a3 + _a1*_a2 + 1, -_a1*_a2*_a3*(_a0*_a2 + _a1*_a2*_a3 - _a1*_a2 - 1)*(_a0*_a1*_a2**2*_a3 - _a1**2*_a2**2*_a3**2 + 3*_a1**2*_a2**2*_a3 - 2*_a1**2*_a2**2 - _a1*_a2*_a3 + 2))

def cubic_jury(_a0: Any, _a1: Any, _a2: Any) -> Any:
    'Jury conditions of z^3 + c2 z^2 + c1 z + c0 (each > 0 iff Schur); arguments _a0 = c_2, _a1 = c_1, _a2 = c_0'
    return (_a0 + _a1 + _a2 + 1, -_a0 + _a1 - _a2 + 1, 1 - _a2, _a2 + 1, -_a0**2*_a2**2 + 2*_a0*_a1*_a2 - _a1**2 + _a2**4 - 2*_a2**2 + 1)

def forcing_B() -> Any:
    'B of (forced): the direction in xi through which the residual g enters'
    return (0, 1, 0)

def g_of_residuals(_a0: Any, _a1: Any, _a2: Any, _a3: Any, _a4: Any, _a5: Any) -> Any:
    'g of (g): the forcing of (forced) by derivative error nu and action error eps_u; arguments _a0 = T_c, _a1 = k_2, _a2 = rho, _a3 = nu_k, _a4 = a, _a5 = varepsilon_{u,k}'
    return -_a0*_a1*_a2*_a3 + _a0*_a4*_a5

def iss_gain_squared(_a0: Any, _a1: Any, _a2: Any, _a3: Any, _a4: Any, _a5: Any, _a6: Any, _a7: Any) -> Any:
    'K^2 = B^T P B / (lambda_min(P) (1 - gamma)^2) of (iss); P by its upper triangle; arguments _a0 = p_{11}, _a1 = p_{12}, _a2 = p_{13}, _a3 = p_{22}, _a4 = p_{23}, _a5 = p_{33}, _a6 = \\lambda_{\\min}(P), _a7 = gamma'
    return _a3/(_a6*(_a7**2 - 2*_a7 + 1))

def x1_next(_a0: Any, _a1: Any, _a2: Any, _a3: Any, _a4: Any) -> Any:
    'x1_k of (x1d); arguments _a0 = x_{1,k-1}, _a1 = x_{2,k-1}, _a2 = a_k, _a3 = d_k, _a4 = T_c'
    return _a0 + _a1*_a2*_a4 + _a3*_a4

def x2_next(_a0: Any, _a1: Any, _a2: Any) -> Any:
    'x2_k of (x2d); arguments _a0 = x_{2,k-1}, _a1 = u_{k-1}, _a2 = T_c'
    return _a0 + _a1*_a2

def expert_u(_a0: Any, _a1: Any, _a2: Any, _a3: Any, _a4: Any, _a5: Any) -> Any:
    'the privileged expert action u_p of (x2r)-(up); arguments _a0 = e_k, _a1 = x_{2,k}, _a2 = d_k, _a3 = a_k, _a4 = k_1, _a5 = k_2'
    return _a5*(-_a1 + (_a0*_a4 - _a2)/_a3)

def student_u(_a0: Any, _a1: Any, _a2: Any, _a3: Any, _a4: Any, _a5: Any, _a6: Any) -> Any:
    'the structured student action of (studentlaw), before saturation; arguments _a0 = e_k, _a1 = \\delta x_{1\\,k}, _a2 = x_{2,k}, _a3 = x_{2,k-1}, _a4 = alphahat, _a5 = k_1, _a6 = k_2'
    return _a0*_a4*_a5*_a6 - _a1*_a4*_a6 - _a2*_a6 + _a3*_a6

def observer_p(_a0: Any, _a1: Any, _a2: Any, _a3: Any) -> Any:
    'p_k of the sampled DOB integrator (dobsampled); arguments _a0 = p_{k-1}, _a1 = x_{2,k-1}, _a2 = \\hat{d}_{k-1}, _a3 = T_c'
    return _a0 + _a1*_a3 + _a2*_a3

def observer_dhat(_a0: Any, _a1: Any, _a2: Any) -> Any:
    'dhat_k = L (x1_k - p_k) of (dob); arguments _a0 = x_{1,k}, _a1 = p_k, _a2 = L'
    return _a2*(_a0 - _a1)

def observer_u(_a0: Any, _a1: Any, _a2: Any, _a3: Any, _a4: Any) -> Any:
    'the DOB action of (dobcontrol), before saturation; arguments _a0 = e_k, _a1 = \\hat{d}_k, _a2 = x_{2,k}, _a3 = k_1, _a4 = k_2'
    return _a4*(_a0*_a3 - _a1 - _a2)

def observer_M(_a0: Any, _a1: Any, _a2: Any, _a3: Any, _a4: Any) -> Any:
    'M(a, L) of the sampled DOB loop (dobloop), row-major 3x3; arguments _a0 = a, _a1 = L, _a2 = k_1, _a3 = k_2, _a4 = T_c'
    return (1, _a0*_a4, 0, -_a1*_a3*_a4 - _a2*_a3*_a4, -_a3*_a4 + 1, _a1*_a3*_a4, _a1*_a4, _a4, -_a1*_a4 + 1)

def observer_charpoly(_a0: Any, _a1: Any, _a2: Any, _a3: Any, _a4: Any) -> Any:
    '(c2, c1, c0) of det(z I - M(a, L)) of the sampled DOB loop; arguments _a0 = a, _a1 = L, _a2 = k_1, _a3 = k_2, _a4 = T_c'
    return (_a1*_a4 + _a3*_a4 - 3, _a0*_a1*_a3*_a4**2 + _a0*_a2*_a3*_a4**2 - 2*_a1*_a4 - 2*_a3*_a4 + 3, _a0*_a1*_a2*_a3*_a4**3 - _a0*_a1*_a3*_a4**2 - _a0*_a2*_a3*_a4**2 + _a1*_a4 + _a3*_a4 - 1)

def observer_L_minus_1(_a0: Any, _a1: Any, _a2: Any, _a3: Any) -> Any:
    'the L at which the DOB loop has an eigenvalue at z = -1; arguments _a0 = a, _a1 = k_1, _a2 = k_2, _a3 = T_c'
    return 2*(_a0*_a1*_a2*_a3**2 - 2*_a2*_a3 + 4)/(_a3*(_a0*_a1*_a2*_a3**2 - 2*_a0*_a2*_a3 + 4))

def alpha_u(_a0: Any, _a1: Any, _a2: Any, _a3: Any) -> Any:
    'the action-derived label alpha^u of (alphau); arguments _a0 = u_{p,k}, _a1 = k_2, _a2 = q_k, _a3 = \\Delta x_{2\\,k}'
    return (_a0 - _a1*_a3)/(_a1*_a2)

def action_per_gain(_a0: Any, _a1: Any, _a2: Any) -> Any:
    'v of (cornerbound): u = k2 v^T xi, v = c(a alphahat)/a with s = 1/a, affine in (s, alphahat); arguments _a0 = alphahat, _a1 = s, _a2 = k_1'
    return (_a0*_a2, -_a1, -_a0 + _a1)

def reference_step_direction() -> Any:
    'the direction in xi of a reference step at rest (reststep), per unit step'
    return (1, 0, 0)

def regime_jump_vector(_a0: Any, _a1: Any, _a2: Any, _a3: Any, _a4: Any) -> Any:
    'v_k of (jumpdir): xi_k = A_d(rho_{k-1}) xi_{k-1} + v_k at a change of a_k, d_k; arguments _a0 = T_c, _a1 = \\Delta a_k, _a2 = \\Delta d_k, _a3 = x_{2,k-1}, _a4 = x_{2,k}'
    return (-_a0*_a1*_a3 - _a0*_a2, _a1*_a4 + _a2, _a1*_a3 + _a2)

def regime_jump_direction(_a0: Any) -> Any:
    'h = dv_k/dDelta d of (jumpdir): the direction of a regime change in xi; arguments _a0 = T_c'
    return (-_a0, 1, 1)

def action_jump_direction() -> Any:
    'the direction of the Tc Delta a u_{k-1} part of v_k of (jumpdir)'
    return (0, 1, 0)
