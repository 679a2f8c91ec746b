"""A fast guard in CI: hand-picked mutants of the trust-critical list, each shown to be killed.

``make mutation`` (mutmut, docs/testing.md) is too slow for every push.  This guard re-checks, in
about a minute, that the proof steps behind every printed proved statement are still protected: each
row of ``MUTANTS`` removes or weakens one proof step by patching one line of the source in a
temporary copy of the package, and runs the tests that must notice (``-x``: the first failure is
enough) in a subprocess against that copy.  The row passes only if those tests *fail* (pytest exit
status 1, not a collection error), and the unpatched copy must pass the same tests first.

The table also covers what mutmut cannot mutate: decorated functions (the ``gamma_upper_exact``
property, the ``lru_cache``d ``frozen_interval``, ``MatrixAudit.valid``) and module-level tables
(the verdict -> exit code map).  Every printed proved statement has at least one row
(``test_the_table_covers_every_printed_statement``), and every kind on tests/trust_critical.py has
at least one row in one of its modules.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
import trust_critical

ROOT = Path(__file__).resolve().parents[1]

#: The statements certify prints as proved (or decides on), each of which the table must guard.
STATEMENTS = {
    "valid": "'valid' / VALID: the exact check of (lmi) at both endpoints",
    "lambda_min": "'lambda_min(P) >= t (rigorous lower bound)' and the endpoint margins, and their printing",
    "gamma": "'gamma <= g proved exactly', and its printing",
    "iss": "the (iss) constant and the ultimate bound, proved upper bounds",
    "switching": "'refuted: an endpoint switching product with spectral radius > 1 (proved in ball arithmetic)'",
    "frozen": "the frozen-rho interval in closed form (Jury) and the frozen refutation",
    "verdict": "the verdict (certified / refuted / inconclusive) and its exit code",
    "certificate": "what a certificate file is: strict decoding and the canonical sha256",
    "supplied": "the supplied-P audit (appendix): valid only by the exact check",
    "polynomial": "'valid' for a polynomial (SOS) certificate (Q > 0, S_i > 0, the decrease identities) and its JSR bound",
    "convex": "'valid' for a convex-norm certificate (Q > 0, the Hessian identity with H > 0, every vertex's decrease)",
    "convex-region": "'valid' for a convex regional certificate (the norm, |u| <= u_max at the four corners, canonical claims, dwell)",
    "rate": "'valid' for a rate-bounded certificate (P_j > 0, M(rho) > 0 on every piece) and its proved margin",
    "region": "'valid' for a regional certificate (invariance, |u| <= u_max at the four corners, canonical claims)",
    "jsr_polytope": "'JSR = lambda exactly' of certify jsr / 'valid' for certify.jsr_polytope/1 (lambda isolated, "
    "product v_0 = s lambda^k v_0 with v_0 != 0, every A_i v_j in lambda absco(V), V spanning)",
}


@dataclass(frozen=True)
class Mutant:
    id: str
    statement: str  # a key of STATEMENTS
    path: str  # the file patched
    old: str  # must occur exactly once in it
    new: str
    tests: tuple[str, ...]  # node ids that must fail


A = "tests/test_adversarial_"
MUTANTS = (
    Mutant(
        "pd-last-minor-zero",
        "valid",
        "certify/engine/linalg.py",
        "        if pivot <= 0:\n            return False",
        "        if pivot < 0 or (pivot == 0 and k < n - 1):\n            return False",
        (A + "linalg.py::test_singular_psd_with_positive_float_estimate_is_not_positive_definite",),
    ),
    Mutant(  # a file's hundreds of unrelated 400-digit denominators folded into one lcm of gigabytes
        "lcm-fold-without-the-size-limit",
        "valid",
        "certify/engine/linalg.py",
        "            if d.bit_length() > MAX_DENOMINATOR_BITS:  # the fold stops here: its cost is bounded by the limit",
        "            if False:",
        (A + "linalg.py::test_the_lcm_of_many_denominators_stops_at_the_limit",),
    ),
    Mutant(  # the bound bits(lcm) <= sum of bits(q) skipped: every lcm taken at once, however large
        "lcm-always-at-once",
        "valid",
        "certify/engine/linalg.py",
        "    if sum(map(int.bit_length, denominators)) <= MAX_DENOMINATOR_BITS:",
        "    if True:",
        (A + "linalg.py::test_the_lcm_of_many_denominators_stops_at_the_limit",),
    ),
    Mutant(  # an elimination of any size started (memory grows as n^3 b before the next checkpoint)
        "elimination-without-the-size-limit",
        "valid",
        "certify/engine/linalg.py",
        "    if n**3 * bits > MAX_ELIMINATION_BITS:",
        "    if False:",
        (A + "linalg.py::test_an_elimination_past_the_size_limit_decides_nothing",),
    ),
    Mutant(  # the exact products A^T P A of a 16-state file past the budget
        "congruence-without-the-budget",
        "valid",
        "certify/engine/linalg.py",
        "        checkpoint()  # n^2 products of up to 2^16-bit integers per row",
        "        pass",
        (A + "linalg.py::test_a_congruence_stops_between_its_rows_when_the_budget_is_spent",),
    ),
    Mutant(  # one corner: every leading minor but the last (the whole matrix) is checked
        "pd-skips-last-minor",
        "valid",
        "certify/engine/linalg.py",
        "    for k in range(n):\n        pivot = work[k][k]",
        "    for k in range(n - 1):\n        pivot = work[k][k]",
        (A + "linalg.py::test_float_positive_estimate_on_an_indefinite_matrix",),
    ),
    Mutant(  # the Stein matrix P - A^T P A without P's rescaling to the common denominator
        "stein-unscaled-P",
        "valid",
        "certify/engine/linalg.py",
        "tuple(Fraction(a2 * x - y, denominator)",
        "tuple(Fraction(x - y, denominator)",
        ("tests/test_exact.py::test_endpoint_matrices_use_exact_Ad",),
    ),
    Mutant(
        "endpoint-lmi-by-float",
        "valid",
        "certify/engine/exact.py",
        "        if not is_positive_definite(M):",
        "        if not min_eig_estimate(M) > 0:",
        (A + "verify.py::test_float_says_valid_but_the_certificate_is_invalid",),
    ),
    Mutant(
        "P-positive-by-float",
        "valid",
        "certify/engine/exact.py",
        "    P_pd = symmetric and is_positive_definite(P)",
        "    P_pd = symmetric and min_eig_estimate(P) > 0",
        (A + "verify.py::test_a_non_positive_definite_P_is_named_even_when_float_calls_it_positive",),
    ),
    Mutant(
        "A_d-sign",
        "valid",
        "certify/derived.py",
        "    return (1, -_a2, 0, _a0*_a1*_a2*_a3, -_a1*_a2 + 1, _a1*_a2*(1 - _a3), 0, 1, 0)",
        "    return (1, _a2, 0, _a0*_a1*_a2*_a3, -_a1*_a2 + 1, _a1*_a2*(1 - _a3), 0, 1, 0)",
        (
            A + "frozen.py::test_closed_form_limit_and_the_boundary_itself",
            "tests/test_exact.py::test_endpoint_matrices_use_exact_Ad",
        ),
    ),
    Mutant(
        "lambda-min-is-the-estimate",
        "lambda_min",
        "certify/engine/linalg.py",
        "    estimate, e = _scaled_min_eig(M)\n    power = Fraction(2) ** e\n",
        "    estimate, e = _scaled_min_eig(M)\n    power = Fraction(2) ** e\n    return Fraction(estimate) * power\n",
        (A + "linalg.py::test_diagonal_entry_rounded_up_to_the_float_above",),
    ),
    Mutant(
        "lambda-min-unchecked-backoff",
        "lambda_min",
        "certify/engine/linalg.py",
        "        if is_positive_definite(shift(M, t)):",
        "        if True:",
        (A + "linalg.py::test_ill_conditioned_estimate_above_the_truth_gives_a_proved_bound_anyway",),
    ),
    Mutant(
        "gershgorin-plus-one",
        "lambda_min",
        "certify/engine/linalg.py",
        "    return min(M[i][i] - sum(abs(M[i][j]) for j in range(len(M)) if j != i) for i in range(len(M))) - 1",
        "    return min(M[i][i] - sum(abs(M[i][j]) for j in range(len(M)) if j != i) for i in range(len(M))) + 1",
        (A + "linalg.py::test_estimator_that_lies_grossly_still_gives_a_rigorous_bound",),
    ),
    Mutant(
        "format-lower-bound-rounds-up",
        "lambda_min",
        "certify/numbers.py",
        "upward=False), digits)",
        "upward=True), digits)",
        (A + "bounds.py::test_nearest_rounding_would_print_a_false_bound_here",),
    ),
    Mutant(
        "lower-bound-float-nearest",
        "lambda_min",
        "certify/numbers.py",
        "    return f if Fraction(f) <= x else math.nextafter(f, -math.inf)",
        "    return f",
        (A + "bounds.py::test_float_bounds_are_the_nearest_floats_on_the_safe_side",),
    ),
    Mutant(
        "gamma-upper-skips-exact-loop",
        "gamma",
        "certify/engine/exact.py",
        "        while Fraction(g) ** 2 < self.gamma_squared_upper:",
        "        while False:",
        (A + "verify.py::test_gamma_upper_exact_steps_above_a_square_root_that_rounds_down",),
    ),
    Mutant(
        "gamma-squared-unproved",
        "gamma",
        "certify/engine/exact.py",
        "        if all(is_positive_definite(subtract(tuple(tuple(g2 * x for x in row) for row in P), M)) for M in APA):",
        "        if True:",
        (A + "verify.py::test_first_backoff_above_a_too_small_estimate_is_not_yet_a_proof",),
    ),
    Mutant(
        "format-upper-bound-rounds-down",
        "gamma",
        "certify/numbers.py",
        "upward=True), digits)",
        "upward=False), digits)",
        (A + "bounds.py::test_nearest_rounding_would_print_a_false_bound_here",),
    ),
    Mutant(
        "best-gamma-reports-the-estimate",
        "gamma",
        "certify/engine/contraction.py",
        "    gamma = check.gamma_upper\n",
        "    gamma = check.gamma\n",
        (A + "verify.py::test_best_gamma_reports_the_proved_bound_not_the_estimate",),
    ),
    Mutant(
        "iss-from-estimates",
        "iss",
        "certify/engine/contraction.py",
        "    K2 = derived.iss_gain_squared(*_upper(P), verification.lambda_min_P_lower, Fraction(gamma_up))",
        "    K2 = derived.iss_gain_squared(*_upper(P), Fraction(verification.lambda_min_P), Fraction(verification.gamma))",
        (A + "verify.py::test_iss_constant_from_estimates_is_too_small_and_the_proved_one_above_the_truth",),
    ),
    Mutant(
        "ultimate-bound-nearest",
        "iss",
        "certify/engine/contraction.py",
        "    bound = math.nextafter(math.nextafter(iss.constant * float(gb), math.inf), math.inf)",
        "    bound = iss.constant * float(gb)",
        (A + "verify.py::test_g_bar_is_the_vertex_maximum_and_the_ultimate_bound_rounds_up",),
    ),
    Mutant(
        "witness-radius-not-proved",
        "switching",
        "certify/engine/witness/radius_proof.py",
        "            return bits if verdict else None",
        "            return bits",
        (A + "switching.py::test_a_claimed_radius_is_a_claim_the_ball_proof_must_prove",),
    ),
    Mutant(
        "root-outside-strict",
        "switching",
        "certify/engine/frozen.py",
        "    return all(v > 0 for v in derived.cubic_jury(*coefficients))",
        "    return all(v >= 0 for v in derived.cubic_jury(*coefficients))",
        (A + "frozen.py::test_has_root_outside_counts_a_root_exactly_on_the_radius",),
    ),
    Mutant(
        "product-order-reversed",
        "switching",
        "certify/engine/witness/ball_product.py",
        "            product = powers[key] * product",
        "            product = product * powers[key]",
        (A + "switching.py::test_ball_product_order_and_powers_by_hand",),
    ),
    Mutant(
        "frozen-by-float-radius",
        "frozen",
        "certify/engine/frozen.py",
        "    return all(v > 0 for v in derived.frozen_jury(system.k1, system.k2, system.Tc, r))",
        "    return spectral_radius(system, float(r)) < 1",
        (A + "frozen.py::test_one_ulp_from_the_frozen_limit_the_exact_test_is_right_and_floats_are_not",),
    ),
    Mutant(
        "frozen-interval-drops-a-jury-condition",
        "frozen",
        "certify/engine/frozen.py",  # lru_cache: mutmut skips it
        "    conditions = [sp.expand(c) for c in derived.frozen_jury(k1, k2, Tc, rho)]",
        "    conditions = [sp.expand(c) for c in derived.frozen_jury(k1, k2, Tc, rho)][:-1]",
        (A + "frozen.py::test_closed_form_limit_and_the_boundary_itself",),
    ),
    Mutant(
        "decide-accepts-truthy",
        "verdict",
        "certify/auditing/checklist.py",
        "    if ok is not True:",
        "    if not ok:",
        (A + "verdict.py::test_decide_does_not_accept_a_truthy_non_boolean_verification",),
    ),
    Mutant(
        "exactly-verified-accepts-truthy",
        "verdict",
        "certify/auditing/checklist.py",
        "    if verification.valid is not True:",
        "    if not verification.valid:",
        ("tests/test_checklist.py::test_exactly_verified_demands_the_boolean_true_and_the_same_system_and_interval",),
    ),
    Mutant(
        "exit-codes-swapped",
        "verdict",
        "certify/verdict.py",  # a module-level table: mutmut skips it
        "    Verdict.CERTIFIED: ExitCode.CERTIFIED,\n    Verdict.REFUTED: ExitCode.REFUTED,",
        "    Verdict.CERTIFIED: ExitCode.REFUTED,\n    Verdict.REFUTED: ExitCode.CERTIFIED,",
        (A + "verdict.py::test_exit_codes_are_the_documented_numbers_for_every_verdict",),
    ),
    Mutant(
        "certified-without-valid-verification",
        "verdict",
        "certify/engine/decide.py",
        "        if self.verdict is Verdict.CERTIFIED and (self.verification is None or not self.verification.valid):",
        "        if False:",
        (A + "verdict.py::test_a_certified_result_cannot_be_built_without_a_valid_verification",),
    ),
    Mutant(
        "certify-on-the-solver-word",
        "verdict",
        "certify/engine/decide.py",
        "    if check.valid:",
        "    if solution.ok:",
        (A + "verdict.py::test_certify_interval_certifies_only_through_the_exact_check",),
    ),
    Mutant(
        "hash-ignores-P",
        "certificate",
        "certify/engine/certificate.py",
        '        return json.dumps(self.core(), sort_keys=True, separators=(",", ":"))',
        '        return json.dumps({k: v for k, v in self.core().items() if k != "P"}, sort_keys=True, separators=(",", ":"))',
        (A + "verdict.py::test_canonical_json_and_hash_are_pinned_and_cover_every_entry_of_P",),
    ),
    Mutant(
        "json-numbers-through-float",
        "certificate",
        "certify/engine/certificate.py",
        "    return Fraction(text)",
        "    return Fraction(float(text))",
        (A + "verdict.py::test_bare_json_numbers_beyond_float_precision_are_read_exactly",),
    ),
    Mutant(
        "duplicate-keys-last-wins",
        "certificate",
        "certify/engine/certificate.py",
        "        if key in obj:",
        "        if False:",
        (A + "verdict.py::test_strict_decoding_refuses_what_a_lenient_reader_would_guess",),
    ),
    Mutant(
        "supplied-valid-by-float",
        "supplied",
        "certify/engine/supplied.py",  # a property: mutmut skips it
        "        return self.verification.valid",
        "        return self.lambda_min_P > 0 and all(m > 0 for m in self.endpoint_min_eigs)",
        (A + "verdict.py::test_supplied_P_audit_takes_its_verdict_from_the_exact_check_not_the_float_numbers",),
    ),
    Mutant(
        "sos-Q-positive-by-float",
        "polynomial",
        "certify/engine/sos/check.py",
        "    if not is_positive_definite(cert.Q):",
        "    if not lam_Q > 0:",
        (A + "sos.py::test_an_indefinite_Q_the_floats_call_positive_cannot_certify_an_unstable_matrix",),
    ),
    Mutant(
        "sos-S-ldl-skipped",
        "polynomial",
        "certify/engine/sos/check.py",
        "        if not is_positive_definite(S):",
        "        if not margins[-1] > 0:",
        (A + "sos.py::test_a_singular_S_the_floats_call_positive_cannot_certify_a_matrix_of_spectral_radius_one",),
    ),
    Mutant(
        "sos-basis-drops-monomials",
        "polynomial",
        "certify/engine/sos/polynomial.py",  # lru_cache: mutmut skips it
        "    for first in range(degree, -1, -1):",
        "    for first in range(degree, 0, -1):",
        (A + "sos.py::test_the_proved_numbers_of_a_valid_certificate_are_bounds",),
    ),
    Mutant(
        "convex-check-only-one-vertex",
        "convex",
        "certify/engine/convex/check.py",
        "    for i, (A, S) in enumerate(zip(transformed, cert.S)):",
        "    for i, (A, S) in enumerate(zip(transformed[:1], cert.S[:1])):",
        ("tests/test_convex_exact.py::test_the_second_vertex_is_checked",),
    ),
    Mutant(
        "convex-only-the-lower-end",
        "convex",
        "certify/engine/convex/certificate.py",
        "zip(A0, A1)) for r in self._interval()\n",
        "zip(A0, A1)) for r in self._interval()[:1] * 2\n",
        ("tests/test_convex_exact.py::test_both_ends_of_the_family_interval_are_checked",),
    ),
    Mutant(
        "convex-skip-the-hessian-gram",
        "convex",
        "certify/engine/convex/check.py",
        "        reasons += _convexity_reasons(cert, V)",
        "        reasons += []",
        ("tests/test_convex_exact.py::test_a_nonconvex_form_is_rejected_by_the_hessian_gram",),
    ),
    Mutant(
        "convex-hessian-gram-psd-by-float",
        "convex",
        "certify/engine/convex/check.py",
        "    if not is_positive_definite(cert.H):",
        "    if not min_eig_estimate(cert.H) >= 0:",
        ("tests/test_convex_exact.py::test_a_singular_hessian_gram_is_rejected_although_floats_call_it_psd",),
    ),
    Mutant(
        "convex-hessian-identity-skipped",
        "convex",
        "certify/engine/convex/check.py",
        "    wrong = gram_mismatch(cert.H, cert.hessian_basis, hessian_form(V, cert.dimension))",
        "    wrong = []",
        ("tests/test_convex_exact.py::test_a_positive_definite_H_that_is_not_the_hessian_is_rejected",),
    ),
    Mutant(
        "convex-decay-above-one-accepted",
        "convex",
        "certify/engine/convex/check.py",
        "    if cert.family is not None and cert.decay > 1:",
        "    if False:",
        ("tests/test_convex_exact.py::test_decay_above_one_does_not_prove_a_family_stable",),
    ),
    Mutant(
        "convex-hessian-off-diagonal-once",
        "convex",
        "certify/engine/convex/hessian.py",
        "            for j in range(variables):",
        "            for j in range(i, variables):",
        ("tests/test_convex_exact.py::test_hessian_form_of_a_square_of_a_quadratic",),
    ),
    Mutant(
        "convex-region-one-corner-identity",
        "convex-region",
        "certify/engine/convex/region_check.py",
        "    for k, (bound, line) in enumerate(zip(cert.corners, _corner_lines(system, domain, norm))):",
        "    for k, (bound, line) in enumerate(zip(cert.corners[:1], _corner_lines(system, domain, norm))):",
        ("tests/test_convex_region.py::test_the_last_corner_identity_is_checked",),
    ),
    Mutant(
        "convex-region-one-corner-below-u_max",
        "convex-region",
        "certify/engine/convex/region_check.py",
        "    corner_ok = not reasons and all(system.k2**n * b.M <= domain.u_max**n for b in cert.corners)",
        "    corner_ok = not reasons and all(system.k2**n * b.M <= domain.u_max**n for b in cert.corners[:1])",
        ("tests/test_convex_region.py::test_the_last_corner_bound_must_be_below_u_max",),
    ),
    Mutant(  # one side of 1: a growing power (x > 1) is never decided early
        "power-exits-only-below-one",
        "region",
        "certify/engine/rational.py",
        "            if (base <= bound) == shrinking:  # x < 1: proved <= bound; x > 1: proved > bound",
        "            if shrinking and base <= bound:",
        ("tests/test_dwell.py::test_pow_upper_at_most_stays_short_for_exponents_read_from_a_file",),
    ),
    Mutant(  # the squared bases are not read: the power is computed in full, for days at 1e12
        "power-no-early-exit",
        "region",
        "certify/engine/rational.py",
        "            if (base <= bound) == shrinking:  # x < 1: proved <= bound; x > 1: proved > bound\n                return shrinking",
        "            pass",
        ("tests/test_dwell.py::test_pow_upper_at_most_stays_short_for_exponents_read_from_a_file",),
    ),
    Mutant(  # the base x itself read as pow_upper(x, 1): R(x) > x, so x <= bound proves nothing
        "power-exit-at-the-unrounded-base",
        "region",
        "certify/engine/rational.py",
        "    shrinking = x < 1  # x = 0 or 1: every squared base is x itself",
        "    shrinking = x < 1\n    if (x <= bound) == shrinking and n:\n        return shrinking",
        ("tests/test_dwell.py::test_pow_upper_at_most_hand_cases",),
    ),
    Mutant(
        "convex-region-dwell-squared-like-the-ellipsoid",
        "convex-region",
        "certify/engine/convex/region_check.py",
        "    return pow_upper_at_most(Fraction(decay), samples, (1 - beta) ** degree)",
        "    return pow_upper_at_most(Fraction(decay), samples, (1 - beta) ** 2)",
        ("tests/test_convex_region.py::test_the_dwell_inequality_has_the_degree_as_exponent",),
    ),
    Mutant(
        "convex-region-norm-not-rechecked",
        "convex-region",
        "certify/engine/convex/region_check.py",
        '    items["the norm certificate is exactly valid"] = verification.valid',
        '    items["the norm certificate is exactly valid"] = True',
        ("tests/test_convex_region.py::test_a_norm_that_fails_its_own_check_fails_the_region",),
    ),
    Mutant(
        "convex-root-upper-is-the-floor",
        "convex-region",
        "certify/engine/convex/roots.py",
        "    r += Fraction(1, 10**places) if places >= 0 else Fraction(10 ** (-places))",
        "    r += 0",
        ("tests/test_convex_exact.py::test_root_bounds_are_on_their_side_and_one_step_apart",),
    ),
    Mutant(
        "rate-determinant-root-check-deleted",
        "rate",
        "certify/engine/rate/definite.py",
        "    return a == b or positive_on(determinant(M), a, b)",
        "    return True",
        (A + "rate.py::test_an_interior_dip_between_the_float_samples_is_caught_by_the_determinant_alone",),
    ),
    Mutant(
        "rate-margin-of-the-last-piece",
        "rate",
        "certify/engine/rate/check.py",
        "        margin = t if margin is None else min(margin, t)",
        "        margin = t",
        (A + "rate.py::test_the_papers_P_is_a_rate_certificate_and_every_proved_number_is_a_bound",),
    ),
    Mutant(
        "rate-hash-always-matches",
        "rate",
        "certify/engine/rate/certificate.py",  # a property: mutmut skips it
        "        return None if self.stored_sha256 is None else self.stored_sha256 == self.sha256()",
        "        return None if self.stored_sha256 is None else True",
        (A + "rate.py::test_check_rate_certificate_reads_the_file_fields",),
    ),
    Mutant(
        "rate-grid-span-property",
        "rate",
        "certify/engine/rate/parametrisation.py",  # a property: mutmut skips it
        "        return self.grid[0], self.grid[-1]\n",
        "        return self.grid[0], self.grid[1]\n",
        (A + "rate.py::test_the_papers_P_is_a_rate_certificate_and_every_proved_number_is_a_bound",),
    ),
    Mutant(
        "rate-family-determinant-one-point-short",
        "rate",
        "certify/engine/rate/polynomial.py",  # past 3x3 (a family's P): det M by interpolation at deg + 1 points
        "    points = [Fraction(k) for k in range(max(bound, 0) + 1)]",
        "    points = [Fraction(k) for k in range(max(bound, 0))]",
        ("tests/test_general_rate.py::test_the_determinant_of_a_polynomial_matrix_is_sympys",),
    ),
    Mutant(
        "region-fast-plant-corners-skipped",
        "region",
        "certify/engine/region/ellipsoid.py",
        "        for s in domain.s_range\n        for alpha in domain.clip",
        "        for s in domain.s_range[1:]\n        for alpha in domain.clip",
        (A + "region.py::test_one_corner_a_hair_past_the_limit_is_caught_though_floats_cannot_see_it",),
    ),
    Mutant(
        "region-corner-margin-strict",
        "region",
        "certify/engine/region/certificate.py",
        "all(m is not None and m >= 0 for m in margins)",
        "all(m is not None and m > 0 for m in margins)",
        (A + "region.py::test_a_corner_exactly_on_the_actuator_limit_is_valid_and_the_action_bound_is_u_max",),
    ),
    Mutant(
        "region-claims-not-compared",
        "region",
        "certify/engine/region/certificate.py",
        '    items["claims are the canonical ones of this P and domain"] = canonical == claims',
        '    items["claims are the canonical ones of this P and domain"] = True',
        (A + "region.py::test_claims_that_hold_but_are_not_canonical_are_invalid",),
    ),
    Mutant(
        "region-s-range-one-end",
        "region",
        "certify/engine/region/domain.py",  # a property: mutmut skips it
        "        return 1 / self.a_range[1], 1 / self.a_range[0]",
        "        return 1 / self.a_range[1], 1 / self.a_range[1]",
        (A + "region.py::test_the_corners_are_the_four_of_the_box",),
    ),
    Mutant(
        "jsr-polytope-one-matrix",
        "jsr_polytope",
        "certify/engine/polytope/norm.py",
        "    for i, A in enumerate(matrices):",
        "    for i, A in enumerate(matrices[:1]):",
        (A + "jsr_polytope.py::test_a_coefficient_a_hair_above_one_cannot_prove_a_false_value",),
    ),
    Mutant(
        "jsr-polytope-one-vertex",
        "jsr_polytope",
        "certify/engine/polytope/norm.py",
        "        for j, terms in enumerate(coefficients[i]):",
        "        for j, terms in enumerate(coefficients[i][:1]):",
        (A + "jsr_polytope.py::test_a_wrong_identity_at_the_last_matrix_and_last_vertex_is_caught",),
    ),
    Mutant(
        "jsr-polytope-sum-one-plus-epsilon",
        "jsr_polytope",
        "certify/engine/polytope/norm.py",
        "    slack = field.sign(field.sub(field.one, total))",
        '    slack = field.sign(field.sub(field.rational("1.000000000001"), total))',
        (A + "jsr_polytope.py::test_a_coefficient_a_hair_above_one_cannot_prove_a_false_value",),
    ),
    Mutant(
        "jsr-polytope-sign-check-skipped",
        "jsr_polytope",
        "certify/engine/polytope/norm.py",
        "        total = field.add(total, c if s >= 0 else field.neg(c))",
        "        total = field.add(total, c)",
        (A + "jsr_polytope.py::test_negative_coefficients_cannot_hide_a_growth_above_the_claim",),
    ),
    Mutant(
        "jsr-polytope-identity-skipped",
        "jsr_polytope",
        "certify/engine/polytope/norm.py",
        "    if not all(field.is_zero(field.sub(x, y)) for x, y in zip(image, claimed)):",
        "    if False:",
        (A + "jsr_polytope.py::test_a_wrong_identity_at_the_last_matrix_and_last_vertex_is_caught",),
    ),
    Mutant(
        "jsr-polytope-span-skipped",
        "jsr_polytope",
        "certify/engine/polytope/norm.py",
        "    if not spans(norm.field, [norm.vertices[k] for k in basis]):",
        "    if False:",
        (A + "jsr_polytope.py::test_vertices_that_do_not_span_cannot_hide_a_growing_direction",),
    ),
    Mutant(
        "jsr-field-sign-by-float",
        "jsr_polytope",
        "certify/engine/polytope/field.py",
        "        for steps in SIGN_STEPS:\n            value = self.ball(a, steps)",
        "        for steps in SIGN_STEPS:\n            return (self.to_float(a) > 0) - (self.to_float(a) < 0)\n            value = self.ball(a, steps)",
        ("tests/test_polytope_norm.py::test_signs_that_floats_cannot_see_are_decided_by_refinement",),
    ),
    Mutant(
        "jsr-lower-bound-skipped",
        "jsr_polytope",
        "certify/engine/jsr/polytope_check.py",
        "        reasons += lower_bound_problems(cert, field)",
        "        reasons += []",
        (A + "jsr_polytope.py::test_a_product_whose_eigenvalue_is_below_the_claim_is_refused",),
    ),
    Mutant(
        "jsr-zero-eigenvector-accepted",
        "jsr_polytope",
        "certify/engine/jsr/polytope_check.py",
        "    if not any(field.sign(x) for x in v0):",
        "    if False:",
        (A + "jsr_polytope.py::test_a_zero_eigenvector_proves_no_lower_bound",),
    ),
    Mutant(
        "jsr-root-count-at-least-one",
        "jsr_polytope",
        "certify/engine/polytope/algebraic.py",
        "        if count != 1:",
        "        if count < 1:",
        (A + "jsr_polytope.py::test_three_roots_in_the_interval_with_a_sign_change_are_refused",),
    ),
    Mutant(
        "jsr-hash-ignores-vertices",
        "jsr_polytope",
        "certify/engine/jsr/polytope_certificate.py",
        '            "vertices": [[_text(e) for e in v] for v in self.vertices],',
        '            "vertices": [],',
        (A + "jsr_polytope.py::test_the_hash_covers_every_vertex_entry_and_every_coefficient",),
    ),
)


#: Hand-made "check only one of them" mutants (issue 22): for every loop over ends, vertices, corners, grid
#: points, pieces, Jury conditions and witness blocks in the exact checkers, the deletion of all but one, and the
#: test that kills it (mutmut changes operators and constants, never these).
ONE_OF_THEM = (
    Mutant(
        "lmi-endpoints-lower-only",
        "valid",
        "certify/engine/exact.py",
        "    lo, hi = (stein(system.A_exact(r), P) for r in rho)",
        "    lo, hi = (stein(system.A_exact(r), P) for r in (rho[0], rho[0]))",
        ("tests/test_exact.py::test_valid_for_one_endpoint_only_is_rejected_naming_the_endpoint",),
    ),
    Mutant(
        "lmi-endpoints-upper-only",
        "valid",
        "certify/engine/exact.py",
        "    lo, hi = (stein(system.A_exact(r), P) for r in rho)",
        "    lo, hi = (stein(system.A_exact(r), P) for r in (rho[1], rho[1]))",
        ("tests/test_exact.py::test_endpoint_matrices_use_exact_Ad",),
    ),
    Mutant(
        "lmi-decide-lower-end-only",
        "valid",
        "certify/engine/exact.py",
        "    for r, M in zip(rho, endpoint):",
        "    for r, M in zip(rho[:1], endpoint[:1]):",
        ("tests/test_exact.py::test_valid_for_one_endpoint_only_is_rejected_naming_the_endpoint",),
    ),
    Mutant(
        "lmi-decide-upper-end-only",
        "valid",
        "certify/engine/exact.py",
        "    for r, M in zip(rho, endpoint):",
        "    for r, M in zip(rho[1:], endpoint[1:]):",
        (A + "verify.py::test_float_says_valid_but_the_certificate_is_invalid",),
    ),
    Mutant(
        "gamma-proved-at-the-lower-end-only",
        "gamma",
        "certify/engine/exact.py",
        "    APA = [congruence(system.A_exact(r), P) for r in rho]",
        "    APA = [congruence(system.A_exact(r), P) for r in rho[:1]]",
        (A + "verify.py::test_first_backoff_above_a_too_small_estimate_is_not_yet_a_proof",),
    ),
    Mutant(
        "gamma-proved-at-the-upper-end-only",
        "gamma",
        "certify/engine/exact.py",
        "    APA = [congruence(system.A_exact(r), P) for r in rho]",
        "    APA = [congruence(system.A_exact(r), P) for r in rho[1:]]",
        (A + "verify.py::test_proved_gamma_is_above_the_truth_where_the_estimate_is_not",),
    ),
    Mutant(
        "symmetry-first-column-only",
        "valid",
        "certify/engine/exact.py",
        "    symmetric = len(P) == system.n and all(P[i][j] == P[j][i] for i in range(len(P)) for j in range(i))",
        "    symmetric = len(P) == system.n and all(P[i][j] == P[j][i] for i in range(len(P)) for j in range(min(i, 1)))",
        ("tests/test_exact.py::test_every_off_diagonal_pair_is_compared_for_symmetry",),
    ),
    Mutant(
        "sos-first-vertex-only",
        "polynomial",
        "certify/engine/sos/check.py",
        "    for i, (A, S) in enumerate(zip(transformed, cert.S)):",
        "    for i, (A, S) in enumerate(zip(transformed[:1], cert.S[:1])):",
        (A + "sos.py::test_coordinates_are_T_equals_R_times_S_in_that_order",),
    ),
    Mutant(
        "sos-last-vertex-only",
        "polynomial",
        "certify/engine/sos/check.py",
        "    for i, (A, S) in enumerate(zip(transformed, cert.S)):",
        "    for i, (A, S) in enumerate(zip(transformed[-1:], cert.S[-1:])):",
        (A + "sos.py::test_coordinates_are_T_equals_R_times_S_in_that_order",),
    ),
    Mutant(
        "sos-decay-from-the-first-vertex",
        "polynomial",
        "certify/engine/sos/check.py",
        "        decay = _decay_bound(cert, min(margin_lower), q_up)",
        "        decay = _decay_bound(cert, margin_lower[0], q_up)",
        (A + "sos.py::test_the_decay_bound_takes_the_smallest_margin_whichever_vertex_has_it",),
    ),
    Mutant(
        "sos-decay-from-the-last-vertex",
        "polynomial",
        "certify/engine/sos/check.py",
        "        decay = _decay_bound(cert, min(margin_lower), q_up)",
        "        decay = _decay_bound(cert, margin_lower[-1], q_up)",
        (A + "sos.py::test_the_proved_numbers_of_a_valid_certificate_are_bounds",),
    ),
    Mutant(
        "sos-identity-target-monomials-only",
        "polynomial",
        "certify/engine/sos/gram.py",
        "    return sorted(m for m in set(form) | set(target) if form.get(m, 0) != target.get(m, 0))",
        "    return sorted(m for m in set(target) if form.get(m, 0) != target.get(m, 0))",
        (A + "sos.py::test_a_gram_matrix_that_adds_or_drops_a_monomial_is_caught",),
    ),
    Mutant(
        "rate-first-grid-point-only",
        "rate",
        "certify/engine/rate/check.py",
        "    for g, V in zip(param.grid, param.vertices):",
        "    for g, V in zip(param.grid[:1], param.vertices[:1]):",
        (A + "rate.py::test_every_grid_point_where_P_is_not_positive_definite_is_named",),
    ),
    Mutant(
        "rate-last-grid-point-only",
        "rate",
        "certify/engine/rate/check.py",
        "    for g, V in zip(param.grid, param.vertices):",
        "    for g, V in zip(param.grid[-1:], param.vertices[-1:]):",
        (A + "rate.py::test_every_grid_point_where_P_is_not_positive_definite_is_named",),
    ),
    Mutant(
        "rate-first-piece-only",
        "rate",
        "certify/engine/rate/check.py",
        "    for piece in pieces:\n        checkpoint()",
        "    for piece in pieces[:1]:\n        checkpoint()",
        (A + "rate.py::test_a_failed_later_piece_leaves_no_proved_number_of_the_pieces_before_it",),
    ),
    Mutant(
        "rate-last-piece-only",
        "rate",
        "certify/engine/rate/check.py",
        "    for piece in pieces:\n        checkpoint()",
        "    for piece in pieces[-1:]:\n        checkpoint()",
        (A + "rate.py::test_the_papers_P_is_a_rate_certificate_and_every_proved_number_is_a_bound",),
    ),
    Mutant(  # a Sturm chain of a file's degree-64 polynomial runs for minutes past the command's budget
        "sturm-chain-without-the-budget",
        "rate",
        "certify/engine/rate/roots.py",
        "        checkpoint()  # a file's degree-64 polynomial of 400-digit coefficients costs minutes per Sturm chain",
        "        pass",
        ("tests/test_adversarial_jsr_polytope.py::test_the_value_checks_stop_when_the_budget_is_spent",),
    ),
    Mutant(  # the value's bisection (up to 8192 steps of a degree-64 sign) past the budget
        "value-bisection-without-the-budget",
        "jsr_polytope",
        "certify/engine/polytope/algebraic.py",
        "            checkpoint()  # each step evaluates q of degree up to 64 at a point of up to 8192 more bits",
        "            pass",
        ("tests/test_adversarial_jsr_polytope.py::test_the_value_checks_stop_when_the_budget_is_spent",),
    ),
    Mutant(  # 49 exact 16 x 16 determinants of one rate piece past the budget
        "interpolated-determinant-without-the-budget",
        "rate",
        "certify/engine/rate/polynomial.py",
        "        checkpoint()  # one exact n x n determinant per point, degree + 1 of them (n = 16: 49)",
        "        pass",
        (A + "rate.py::test_a_large_determinant_stops_between_its_interpolation_points_when_the_budget_is_spent",),
    ),
    Mutant(
        "rate-no-down-pieces",
        "rate",
        "certify/engine/rate/pieces.py",
        "        pieces += [DecreasePiece(a, b, 1, -delta, DOWN) for a, b in _split(lo + delta, hi, down_breaks)]",
        "        pieces += []",
        (A + "rate.py::test_the_papers_P_is_a_rate_certificate_and_every_proved_number_is_a_bound",),
    ),
    Mutant(
        "rate-no-up-pieces",
        "rate",
        "certify/engine/rate/pieces.py",
        "        pieces += [DecreasePiece(a, b, 1, delta, UP) for a, b in _split(lo, hi - delta, up_breaks)]",
        "        pieces += []",
        (A + "rate.py::test_the_papers_P_is_a_rate_certificate_and_every_proved_number_is_a_bound",),
    ),
    Mutant(
        "rate-first-vertex-window-only",
        "rate",
        "certify/engine/rate/pieces.py",
        "    for g in grid:\n        window",
        "    for g in grid[:1]:\n        window",
        (A + "rate.py::test_the_papers_P_is_a_rate_certificate_and_every_proved_number_is_a_bound",),
    ),
    Mutant(
        "rate-last-vertex-window-only",
        "rate",
        "certify/engine/rate/pieces.py",
        "    for g in grid:\n        window",
        "    for g in grid[-1:]:\n        window",
        (A + "rate.py::test_the_papers_P_is_a_rate_certificate_and_every_proved_number_is_a_bound",),
    ),
    Mutant(
        "rate-piece-left-end-only",
        "rate",
        "certify/engine/rate/definite.py",
        "    if not (is_positive_definite(evaluate_matrix(M, a)) and is_positive_definite(evaluate_matrix(M, b))):",
        "    if not is_positive_definite(evaluate_matrix(M, a)):",
        (A + "rate.py::test_both_ends_must_pass_ldlt_even_where_the_determinant_never_vanishes",),
    ),
    Mutant(
        "rate-piece-right-end-only",
        "rate",
        "certify/engine/rate/definite.py",
        "    if not (is_positive_definite(evaluate_matrix(M, a)) and is_positive_definite(evaluate_matrix(M, b))):",
        "    if not is_positive_definite(evaluate_matrix(M, b)):",
        (A + "rate.py::test_both_ends_must_pass_ldlt_even_where_the_determinant_never_vanishes",),
    ),
    Mutant(
        "rate-sturm-sign-at-right-end-only",
        "rate",
        "certify/engine/rate/roots.py",
        "    if not q or sign_at(q, a) <= 0 or sign_at(q, b) <= 0:",
        "    if not q or sign_at(q, b) <= 0:",
        (A + "rate.py::test_sturm_hand_cases_where_a_shortcut_would_lie",),
    ),
    Mutant(
        "region-contraction-at-rho-L-only",
        "region",
        "certify/engine/region/ellipsoid.py",
        "    return all(is_positive_definite(subtract(scaled, congruence(system.A_exact(r), P))) for r in rho)",
        "    return all(is_positive_definite(subtract(scaled, congruence(system.A_exact(r), P))) for r in rho[:1])",
        (A + "region.py::test_a_contraction_that_holds_at_the_lower_end_only_is_refused",),
    ),
    Mutant(
        "region-contraction-at-rho-U-only",
        "region",
        "certify/engine/region/ellipsoid.py",
        "    return all(is_positive_definite(subtract(scaled, congruence(system.A_exact(r), P))) for r in rho)",
        "    return all(is_positive_definite(subtract(scaled, congruence(system.A_exact(r), P))) for r in rho[1:])",
        (A + "region.py::test_contraction_and_lyapunov_items",),
    ),
    Mutant(
        "region-lyapunov-at-rho-L-only",
        "region",
        "certify/engine/region/ellipsoid.py",
        "    lo, hi = (is_positive_definite(subtract(P, congruence(system.A_exact(r), P))) for r in rho)",
        "    lo, hi = (is_positive_definite(subtract(P, congruence(system.A_exact(r), P))) for r in (rho[0], rho[0]))",
        (A + "region.py::test_contraction_and_lyapunov_items",),
    ),
    Mutant(
        "region-lyapunov-at-rho-U-only",
        "region",
        "certify/engine/region/ellipsoid.py",
        "    lo, hi = (is_positive_definite(subtract(P, congruence(system.A_exact(r), P))) for r in rho)",
        "    lo, hi = (is_positive_definite(subtract(P, congruence(system.A_exact(r), P))) for r in (rho[1], rho[1]))",
        (A + "region.py::test_contraction_and_lyapunov_items",),
    ),
    Mutant(
        "region-slow-plant-corners-only",
        "region",
        "certify/engine/region/ellipsoid.py",
        "        for s in domain.s_range\n        for alpha in domain.clip",
        "        for s in domain.s_range[:1]\n        for alpha in domain.clip",
        (A + "region.py::test_a_corner_exactly_on_the_actuator_limit_is_valid_and_the_action_bound_is_u_max",),
    ),
    Mutant(
        "region-alpha-L-corners-only",
        "region",
        "certify/engine/region/ellipsoid.py",
        "        for s in domain.s_range\n        for alpha in domain.clip",
        "        for s in domain.s_range\n        for alpha in domain.clip[:1]",
        (A + "region.py::test_a_corner_exactly_on_the_actuator_limit_is_valid_and_the_action_bound_is_u_max",),
    ),
    Mutant(
        "region-alpha-U-corners-only",
        "region",
        "certify/engine/region/ellipsoid.py",
        "        for s in domain.s_range\n        for alpha in domain.clip",
        "        for s in domain.s_range\n        for alpha in domain.clip[1:]",
        (A + "region.py::test_a_corner_exactly_on_the_actuator_limit_is_valid_and_the_action_bound_is_u_max",),
    ),
    Mutant(
        "region-checker-first-corner-margin-only",
        "region",
        "certify/engine/region/certificate.py",
        "all(m is not None and m >= 0 for m in margins)",
        "all(m is not None and m >= 0 for m in margins[:1])",
        (A + "region.py::test_one_corner_a_hair_past_the_limit_is_caught_though_floats_cannot_see_it",),
    ),
    Mutant(
        "region-action-claim-first-corner-only",
        "region",
        "certify/engine/region/certificate.py",
        "and all(q is not None and claims.action_bound**2 >= system.k2**2 * q for q in t2)",
        "and all(q is not None and claims.action_bound**2 >= system.k2**2 * q for q in t2[:1])",
        (A + "region.py::test_the_checker_items_are_exactly_these_in_this_order",),
    ),
    Mutant(
        "region-canonical-action-first-corner-only",
        "region",
        "certify/engine/region/certificate.py",
        "action_bound=round_up(system.k2 * sqrt_upper(max(corner_forms), dwell.BOUND_DIGITS), CLAIM_DIGITS),",
        "action_bound=round_up(system.k2 * sqrt_upper(max(corner_forms[:1]), dwell.BOUND_DIGITS), CLAIM_DIGITS),",
        (A + "region.py::test_a_corner_exactly_on_the_actuator_limit_is_valid_and_the_action_bound_is_u_max",),
    ),
    Mutant(
        "region-rho-box-lower-end-only",
        "region",
        "certify/engine/region/certificate.py",
        'items["rho box is [a_min alpha_L, a_max alpha_U]"] = tuple(cert.box) == domain.rho_box',
        'items["rho box is [a_min alpha_L, a_max alpha_U]"] = cert.box[0] == domain.rho_box[0]',
        (A + "region.py::test_the_bookkeeping_items_each_fail_alone",),
    ),
    Mutant(
        "region-rho-box-upper-end-only",
        "region",
        "certify/engine/region/certificate.py",
        'items["rho box is [a_min alpha_L, a_max alpha_U]"] = tuple(cert.box) == domain.rho_box',
        'items["rho box is [a_min alpha_L, a_max alpha_U]"] = cert.box[1] == domain.rho_box[1]',
        ("tests/test_region.py::test_tampering_with_a_recomputed_hash",),
    ),
    Mutant(
        "frozen-first-jury-condition-only",
        "frozen",
        "certify/engine/frozen.py",
        "    return all(v > 0 for v in derived.frozen_jury(system.k1, system.k2, system.Tc, r))",
        "    return all(v > 0 for v in derived.frozen_jury(system.k1, system.k2, system.Tc, r)[:1])",
        (A + "frozen.py::test_one_ulp_from_the_frozen_limit_the_exact_test_is_right_and_floats_are_not",),
    ),
    Mutant(
        "frozen-last-jury-condition-only",
        "frozen",
        "certify/engine/frozen.py",
        "    return all(v > 0 for v in derived.frozen_jury(system.k1, system.k2, system.Tc, r))",
        "    return all(v > 0 for v in derived.frozen_jury(system.k1, system.k2, system.Tc, r)[-1:])",
        (A + "frozen.py::test_jury_conditions_agree_with_an_independent_root_radius",),
    ),
    Mutant(
        "cubic-first-jury-condition-only",
        "frozen",
        "certify/engine/frozen.py",
        "    return all(v > 0 for v in derived.cubic_jury(*coefficients))",
        "    return all(v > 0 for v in derived.cubic_jury(*coefficients)[:1])",
        (A + "frozen.py::test_jury_on_hand_cubics_including_every_boundary",),
    ),
    Mutant(
        "cubic-last-jury-condition-only",
        "frozen",
        "certify/engine/frozen.py",
        "    return all(v > 0 for v in derived.cubic_jury(*coefficients))",
        "    return all(v > 0 for v in derived.cubic_jury(*coefficients)[-1:])",
        (A + "frozen.py::test_jury_on_hand_cubics_including_every_boundary",),
    ),
    Mutant(
        "witness-product-first-block-only",
        "switching",
        "certify/engine/witness/ball_product.py",
        "        for M, n in blocks:\n            key",
        "        for M, n in blocks[:1]:\n            key",
        (A + "switching.py::test_a_genuine_witness_is_proved_and_rechecked_independently",),
    ),
    Mutant(
        "witness-product-last-block-only",
        "switching",
        "certify/engine/witness/ball_product.py",
        "        for M, n in blocks:\n            key",
        "        for M, n in blocks[-1:]:\n            key",
        (A + "switching.py::test_a_genuine_witness_is_proved_and_rechecked_independently",),
    ),
    Mutant(
        "schur-cohn-first-step-only",
        "switching",
        "certify/engine/witness/schur_cohn.py",
        "        n = len(a) - 1\n        a = [an * a[j + 1] - a0 * a[n - 1 - j] for j in range(n)]",
        "        return False",
        (A + "switching.py::test_exact_radius_above_one_with_float_radius_below_one_is_proved_by_the_balls",),
    ),
    Mutant(
        "witness-blocks-first-checked-only",
        "switching",
        "certify/engine/witness/structured.py",
        "    for r, n in witness.blocks:",
        "    for r, n in witness.blocks[:1]:",
        (A + "switching.py::test_a_witness_whose_blocks_were_swapped_is_not_rechecked_as_valid",),
    ),
    Mutant(
        "witness-blocks-last-checked-only",
        "switching",
        "certify/engine/witness/structured.py",
        "    for r, n in witness.blocks:",
        "    for r, n in witness.blocks[-1:]:",
        (A + "switching.py::test_a_witness_whose_blocks_were_swapped_is_not_rechecked_as_valid",),
    ),
    Mutant(
        "convex-decay-margin-from-the-first-vertex",
        "convex",
        "certify/engine/convex/check.py",
        "    margin = min(min_eig_lower_bound(S) for S in cert.S)",
        "    margin = min(min_eig_lower_bound(S) for S in cert.S[:1])",
        ("tests/test_convex_exact.py::test_the_decay_bound_takes_the_smallest_margin_whichever_vertex_has_it",),
    ),
    Mutant(
        "convex-decay-margin-from-the-last-vertex",
        "convex",
        "certify/engine/convex/check.py",
        "    margin = min(min_eig_lower_bound(S) for S in cert.S)",
        "    margin = min(min_eig_lower_bound(S) for S in cert.S[-1:])",
        ("tests/test_convex_exact.py::test_the_decay_bound_takes_the_smallest_margin_whichever_vertex_has_it",),
    ),
    Mutant(
        "convex-region-action-claim-first-corner-only",
        "convex-region",
        "certify/engine/convex/region_check.py",
        "        and all(claims.action_bound**n >= system.k2**n * b.M for b in cert.corners),",
        "        and all(claims.action_bound**n >= system.k2**n * b.M for b in cert.corners[:1]),",
        ("tests/test_convex_region.py::test_the_action_claim_comes_from_the_worst_corner_whichever_it_is",),
    ),
    Mutant(
        "convex-region-canonical-action-first-corner-only",
        "convex-region",
        "certify/engine/convex/region_check.py",
        "root_upper(max(b.M for b in corners), n, BOUND_DIGITS)",
        "root_upper(max(b.M for b in corners[:1]), n, BOUND_DIGITS)",
        ("tests/test_convex_region.py::test_the_action_claim_comes_from_the_worst_corner_whichever_it_is",),
    ),
    Mutant(
        "convex-region-corner-identity-last-only",
        "convex-region",
        "certify/engine/convex/region_check.py",
        "    for k, (bound, line) in enumerate(zip(cert.corners, _corner_lines(system, domain, norm))):",
        "    for k, (bound, line) in enumerate(zip(cert.corners[-1:], _corner_lines(system, domain, norm)[-1:])):",
        ("tests/test_convex_region.py::test_tampering_any_field_makes_the_certificate_invalid_or_malformed",),
    ),
    Mutant(
        "deployed-convex-valid-by-the-solve",
        "convex-region",
        "certify/deployed_convex.py",
        "        return self.result.valid  # the check solve_convex_region ran: region_check.check, exact",
        "        return self.result.certificate is not None",
        ("tests/test_deployed_convex.py::test_a_convex_region_is_valid_only_by_its_exact_check",),
    ),
    Mutant(
        "region-verdict-without-the-convex-dwell-claim",
        "convex-region",
        "certify/cli/region.py",
        "    if convex is not None and convex.dwell_proved:",
        "    if convex is not None and convex.valid:",
        ("tests/test_deployed_convex.py::test_certify_region_certifies_the_given_clip_only_with_the_dwell_claim",),
    ),
    Mutant(
        "deployed-loop-convex-certificate-unchecked",
        "convex-region",
        "certify/application/deployed_loop.py",
        "        return None if self.convex is None else self.convex.certificate",
        "        return None if self.convex is None else self.convex.result.certificate",
        ("tests/test_deployed_convex.py::test_an_invalid_convex_region_passes_no_audit_item_and_certifies_nothing",),
    ),
    Mutant(
        "audit-regimes-without-the-convex-dwell-claim",
        "convex-region",
        "certify/auditing/items.py",
        "    if claim is None:",
        "    if False:",
        (
            "tests/test_deployed_convex.py::"
            "test_the_audit_items_pass_on_the_convex_region_and_the_dwell_item_needs_its_claim",
        ),
    ),
)
MUTANTS = MUTANTS + ONE_OF_THEM


def _copy_package(dest: Path) -> None:
    """The installed layout of the package (pyproject package-dir): certify/ with derivations, audits and
    paper_checks inside it, plus the tests and pyproject.toml, so ``import certify`` resolves to the copy."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    shutil.copytree(ROOT / "certify", dest / "certify", ignore=ignore)
    for folder in ("derivations", "audits", "paper_checks"):
        shutil.copytree(ROOT / folder, dest / "certify" / folder, ignore=ignore, dirs_exist_ok=True)
    (dest / "tests").mkdir()
    for name in {t.split("::")[0].split("/")[-1] for m in MUTANTS for t in m.tests} | {
        "conftest.py",
        "_adversarial.py",
        "_lazy.py",
        "_strategies.py",
        "cli_runner.py",
        "general_systems.py",
    }:
        shutil.copy2(ROOT / "tests" / name, dest / "tests" / name)
    shutil.copy2(ROOT / "pyproject.toml", dest / "pyproject.toml")


def _pytest(where: Path, tests) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTEST_", "COV_"))}
    env.update(PYTHONDONTWRITEBYTECODE="1", CI="1")  # CI: hypothesis draws the reviewed examples (conftest)
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-x",
            "-p",
            "no:randomly",
            "-p",
            "no:cacheprovider",
            "-p",
            "no:xdist",
            *tests,
        ],
        cwd=where,
        env=env,
        capture_output=True,
        text=True,
        timeout=170,
        check=False,
    )


@pytest.fixture(scope="module")
def pristine(tmp_path_factory) -> Path:
    where = tmp_path_factory.mktemp("guard-pristine")
    _copy_package(where)
    return where


@pytest.mark.slow  # slow: a pytest process per mutant (about 2 s each); the tests that kill the mutants are all in the fast tier
def test_the_copy_is_what_the_subprocess_imports_and_its_tests_pass(pristine):
    probe = subprocess.run(
        [sys.executable, "-c", "import certify, certify.derivations; print(certify.__file__)"],
        cwd=pristine,
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1"},
        check=False,
    )
    assert Path(probe.stdout.strip()).is_relative_to(pristine), probe.stdout + probe.stderr
    tests = sorted({t for m in MUTANTS for t in m.tests})
    run = _pytest(pristine, tests)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-2000:]


@pytest.mark.slow  # slow: a pytest process per mutant (about 2 s each); the tests that kill the mutants are all in the fast tier
@pytest.mark.parametrize("mutant", MUTANTS, ids=[m.id for m in MUTANTS])
def test_mutant_is_killed(mutant, pristine, tmp_path):
    where = tmp_path / "pkg"
    shutil.copytree(pristine, where)
    target = where / mutant.path
    source = target.read_text(encoding="utf-8")
    assert source.count(mutant.old) == 1, (
        f"{mutant.id}: the patched line is not in {mutant.path} exactly once; update the table"
    )
    target.write_text(source.replace(mutant.old, mutant.new), encoding="utf-8")
    run = _pytest(where, mutant.tests)
    assert run.returncode == 1, (
        f"{mutant.id} SURVIVED (pytest exit {run.returncode}): {STATEMENTS[mutant.statement]} "
        "is no longer protected\n" + run.stdout[-3000:] + run.stderr[-2000:]
    )


def test_the_table_covers_every_printed_statement():
    assert {m.statement for m in MUTANTS} == set(STATEMENTS)
    assert len({m.id for m in MUTANTS}) == len(MUTANTS)


def test_every_kind_on_the_list_has_guard_rows_and_pyproject_matches_the_list():
    import mutation_run

    assert mutation_run.config_problems() == []
    for kind in trust_critical.KINDS:
        paths = {m.path for m in kind.modules}
        assert any(m.path in paths for m in MUTANTS), (
            f"kind {kind.name}: add a row to MUTANTS for one of {sorted(paths)}"
        )
    listed = {m.path for m in trust_critical.modules()}
    assert {m.path for m in MUTANTS} <= listed  # the guard patches only listed modules
    for module in trust_critical.modules():  # every listed function exists (the list is not stale)
        trust_critical.critical_functions(module, (ROOT / module.path).read_text(encoding="utf-8"))


def test_every_certificate_kind_certify_knows_is_on_the_list():
    from certify.engine.kinds import KINDS

    on_list = {k.name for k in trust_critical.KINDS} | set(trust_critical.PENDING_KINDS)
    missing = sorted(set(KINDS) - on_list)
    assert not missing, (
        f"certificate kind(s) {missing} are in certify.engine.kinds.KINDS but not on the trust-critical "
        "list: add a Kind(...) entry to tests/trust_critical.py and a row to MUTANTS (docs/testing.md)"
    )


def _collected(killer: str, nodes) -> list[str]:
    """The node ids of ``nodes`` that are the test ``killer`` (itself or one of its parametrised cases)."""
    return [s for s in nodes if s == killer or s.startswith(killer + "[")]


def _slow_tests(files: list[str]) -> set[str]:
    """The node ids marked slow in ``files``, collected by pytest in a subprocess."""
    run = subprocess.run(
        [sys.executable, "-m", "pytest", "--collect-only", "-q", "-m", "slow", "-p", "no:cacheprovider", *files],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    slow = {line.strip() for line in run.stdout.splitlines() if "::" in line}
    assert slow or "no tests collected" in run.stdout or run.returncode == 5, run.stdout[-2000:] + run.stderr[-2000:]
    return slow


def test_every_test_that_kills_a_guard_mutant_is_in_the_fast_tier(collected_slow_marks):
    """Deleting a proof step must fail `make test`: no test the table relies on may be marked slow.

    When this run collected every killer (``make test`` collects the whole suite before -m drops the slow tier),
    their marks are read from that collection; otherwise the killers' files are collected again in a subprocess.
    """
    killers = sorted({t for m in MUTANTS for t in m.tests})
    if all(_collected(t, collected_slow_marks) for t in killers):
        slow = {node for node, marked in collected_slow_marks.items() if marked}
    else:
        slow = _slow_tests(sorted({t.split("::")[0] for t in killers}))
    in_slow = [t for t in killers if any(s == t or s.startswith(t + "[") for s in slow)]
    assert not in_slow, f"guard tests marked slow (they must stay in make test): {in_slow}"


def test_the_cache_reset_under_mutmut_reaches_every_cached_proof_step():
    """conftest's ``_cold_caches_under_mutmut`` clears these before each test in a mutant's run: without it a
    result cached in mutmut's parent process (the paper's frozen interval) hides the mutated code under it."""
    from conftest import _certify_caches

    import certify.engine.frozen
    import certify.engine.frozen_affine
    import certify.engine.lmi  # noqa: F401

    found = {f"{f.__module__}.{f.__name__}" for f in _certify_caches()}
    assert {
        "certify.engine.frozen.frozen_interval",
        "certify.engine.frozen_affine.frozen_set",
        "certify.engine.lmi.cached_maps",
    } <= found
