"""Polynomial (SOS) Lyapunov certificates for arbitrary switching between the endpoint matrices.

solve (cvxpy proposes), candidate (rounding, Peyrl-Parrilo projection), certificate (the file
``certify.polynomial/1``), check (the exact checker, no solver), search (verdicts, maximal rho_U),
lift ((x^T P x)^d from a quadratic certificate), jsr_bound (JSR upper bounds of any matrix set).
"""
