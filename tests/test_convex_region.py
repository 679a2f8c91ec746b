"""The regional certificate on a convex invariant set (``certify.convex-region/1``) for the paper's own clip
(0.5, 12) on a in [0.1, 0.9]: certified, round trip, every field tampered, each corner checked, the dwell
inequality, an independent sympy/mpmath re-check, and the claims in a float simulation of the recursion."""

import copy
import dataclasses
import json
import math
import re
from fractions import Fraction
from types import SimpleNamespace as NS

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.engine import kinds
from certify.engine.convex import region_check, region_solve
from certify.engine.convex.bounds import LinearBound, bound_form, bound_reasons, in_coordinates
from certify.engine.convex.region_certificate import SCHEMA, ConvexRegionCertificate, from_json, load, loads
from certify.engine.convex.region_solve import solve_convex_region
from certify.engine.region.domain import Domain
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError

F = Fraction
PAPER = SampledSystem("10", "100", "1e-4")
DOMAIN = Domain.of(("0.1", "0.9"), ("0", "8"), ("0.5", "12"), "12000")


@pytest.fixture(scope="module")
def solved():
    """(the paper clip's regional solve, the status of each regional-SDP attempt it ran), once per module; the
    objective the deployed loop solves (certify.deployed_convex.OBJECTIVE: one SDP, not balanced's three).
    The list is the fixture's own: a runner that re-creates module fixtures (mutmut reorders tests) starts it
    empty each time."""
    attempts, seen = region_solve.region_norm_attempts, []

    def counted(*args, **kwargs):
        for candidate in attempts(*args, **kwargs):
            seen.append(candidate.status)
            yield candidate

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(region_solve, "region_norm_attempts", counted)
        result = solve_convex_region(PAPER, DOMAIN, objective="reference_step")
    assert result.valid, result.status
    return result, seen


@pytest.fixture(scope="module")
def region(solved):
    return solved[0].certificate


def test_the_paper_clip_gets_a_regional_certificate(region):
    check = region_check.check(region)
    assert check.valid, check.reasons
    assert region.norm.rho == (F(1, 20), F(54, 5)) == DOMAIN.rho_box
    claims = region.claims
    assert 0 < claims.reference_step and 0 < claims.regime_jump == claims.d_step
    assert claims.action_bound <= DOMAIN.u_max
    assert claims.dwell is not None and claims.dwell.jump_mass == 8  # the full d-range width fits under the jump
    assert claims.regime_jump > 8
    lines = region_check.describe(claims, PAPER.Tc)
    assert any(f"N* = {claims.dwell.samples} samples" in line for line in lines)


def test_round_trip_and_certify_verify_dispatch(tmp_path, region):
    path = tmp_path / "region.json"
    region.dump(path)
    kind, again = kinds.read(path)
    assert kind.schema == SCHEMA and again == region and again.stored_sha256 == region.sha256()
    assert kind.check(again).valid


def _bump(text, by=None):
    by = F(1, 10**6) if by is None else by
    return str(F(text) * (1 + by))


def _sym(path_to_matrix, i, j):
    def tamper(obj):
        M = path_to_matrix(obj)
        M[i][j] = _bump(M[i][j])
        M[j][i] = M[i][j]

    return tamper


def _set(path, value):
    def tamper(obj):
        target = obj
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value(target[path[-1]]) if callable(value) else value

    return tamper


TAMPERS = {
    "schema": _set(["schema"], "certify.region/1"),
    "system.k2": _set(["system", "k2"], "101"),
    "system.Tc": _set(["system", "Tc"], "1/20000"),
    "domain.a_range[0]": _set(["domain", "a_range", 0], "0.11"),
    "domain.a_range[1]": _set(["domain", "a_range", 1], "0.8"),
    "domain.d_range[1]": _set(["domain", "d_range", 1], "9"),
    "domain.clip[0]": _set(["domain", "clip", 0], "0.45"),
    "domain.clip[1]": _set(["domain", "clip", 1], "13"),
    "domain.u_max": _set(["domain", "u_max"], "13000"),
    "norm.decay": _set(["norm", "decay"], lambda x: _bump(x, F(1, 10**9))),
    "norm.rho[1]": _set(["norm", "rho", 1], "10"),
    "norm.Q": _sym(lambda o: o["norm"]["Q"], 0, 1),
    "norm.H": _sym(lambda o: o["norm"]["H"], 2, 2),
    "norm.S[1]": _sym(lambda o: o["norm"]["S"][1], 3, 4),
    "norm.coordinates": _set(["norm", "coordinates", 0, 0], "2"),
    "corner 0 M": _set(["bounds", "corners", 0, "M"], _bump),
    "corner 3 M": _set(["bounds", "corners", 3, "M"], _bump),
    "corner 2 W": _sym(lambda o: o["bounds"]["corners"][2]["W"], 1, 7),
    "error M": _set(["bounds", "error", "M"], lambda x: _bump(x, F(-1, 10**6))),
    "w W": _sym(lambda o: o["bounds"]["w"]["W"], 0, 0),
    "directions.regime_jump": _set(["directions", "regime_jump", 0], "-1/1000"),
    "claims.reference_step up": _set(["claims", "reference_step"], _bump),
    "claims.reference_step down": _set(["claims", "reference_step"], lambda x: _bump(x, F(-1, 10**3))),
    "claims.regime_jump": _set(["claims", "regime_jump"], _bump),
    "claims.d_step": _set(["claims", "d_step"], lambda x: _bump(x, F(-1, 10**3))),
    "claims.a_step": _set(["claims", "a_step"], _bump),
    "claims.x2_bound": _set(["claims", "x2_bound"], lambda x: _bump(x, F(-1, 10**3))),
    "claims.error_bound": _set(["claims", "error_bound"], lambda x: _bump(x, F(-1, 10**3))),
    "claims.action_bound": _set(["claims", "action_bound"], lambda x: _bump(x, F(-1, 10**3))),
    "claims.dwell.samples": _set(["claims", "dwell", "samples"], lambda n: int(n) - 1),
    "claims.dwell.samples 1e12": _set(["claims", "dwell", "samples"], 10**12),  # true, not canonical
    "claims.dwell.jump_mass": _set(["claims", "dwell", "jump_mass"], "9"),
    "claims.dwell.gain_mass": _set(["claims", "dwell", "gain_mass"], "1/10"),
    "sha256": _set(["sha256"], "0" * 64),
    "remove a corner": lambda o: o["bounds"]["corners"].pop(),
}


#: tampers that leave a true (weaker) statement: only a trusted hash can reveal them (as for certify.region/1)
WEAKENING = {"domain.u_max"}


def _rehash(obj):
    return from_json({**copy.deepcopy(obj), "sha256": "0" * 64}).sha256()


@pytest.mark.parametrize("rehash", [False, True], ids=["stale-sha", "rehashed"])
@pytest.mark.parametrize("name", sorted(TAMPERS))
def test_tampering_any_field_makes_the_certificate_invalid_or_malformed(region, short_numbers, name, rehash):
    obj = copy.deepcopy(region.to_json())
    TAMPERS[name](obj)
    try:
        if rehash and name != "sha256":
            obj["sha256"] = _rehash(obj)
        cert = loads(json.dumps(obj))
    except CertificateFormatError:
        return  # malformed
    if rehash and name in WEAKENING:
        assert region_check.check(cert).valid
        assert not region_check.check(cert, expected_sha256=region.sha256()).valid
        return
    check = region_check.check(cert)
    assert not check.valid, f"{name}: tampered certificate still valid"


def test_unknown_fields_are_malformed(region):
    obj = region.to_json()
    with pytest.raises(CertificateFormatError, match="unknown field"):
        from_json({**obj, "ellipsoid": "1"})
    with pytest.raises(CertificateFormatError, match="unknown field"):
        from_json({**obj, "norm": {**obj["norm"], "P": [[1]]}})


def _replace_corner(cert: ConvexRegionCertificate, k: int, bound: LinearBound) -> ConvexRegionCertificate:
    corners = list(cert.corners)
    corners[k] = bound
    return ConvexRegionCertificate(
        cert.system, cert.domain, cert.norm, tuple(corners), cert.error, cert.w, cert.claims, cert.directions
    )


def test_the_last_corner_identity_is_checked(region):
    """Corner 3's Gram moved off its identity: only a checker that looked at every corner notices."""
    W = [list(row) for row in region.corners[3].W]
    W[0][0] += F(1, 10**9)
    check = region_check.check(_replace_corner(region, 3, LinearBound(region.corners[3].M, tuple(map(tuple, W)))))
    assert not check.valid
    assert not check.items[
        "|u| <= u_max on B at the four (s, alphahat) corners: k2^(2d) M_c <= u_max^(2d), exact SOS bounds"
    ]
    assert any(r.startswith("corner 3:") for r in check.reasons)


def test_the_last_corner_bound_must_be_below_u_max(region):
    """Corner 3 with M doubled: the identity 2M V - l^6 = z^T (W + M Q) z holds exactly and its Gram is definite, but
    it bounds |u| only by k2 (2M)^(1/6) > u_max: saturation is not excluded at that corner."""
    bound = region.corners[3]
    W = tuple(tuple(w + bound.M * q for w, q in zip(rw, rq)) for rw, rq in zip(bound.W, region.norm.Q))
    check = region_check.check(_replace_corner(region, 3, LinearBound(2 * bound.M, W)))
    assert not check.valid
    assert not check.items[
        "|u| <= u_max on B at the four (s, alphahat) corners: k2^(2d) M_c <= u_max^(2d), exact SOS bounds"
    ]
    assert not any(r.startswith("corner") for r in check.reasons)  # the SOS bound itself is right


def test_the_dwell_inequality_has_the_degree_as_exponent(region):
    """N* is the least N with decay^N <= (1 - beta)^(2d): N* holds, N* - 1 does not."""
    dwell, norm = region.claims.dwell, region.norm
    vals = region_check.norm_values(region.system, region.domain, norm, region.w)
    beta = region_check.jump_mass_bound(region.system, region.domain, vals, dwell.jump_mass, dwell.gain_mass)
    assert 0 < beta < 1
    assert region_check.dwell_holds(norm.decay, norm.degree, dwell.samples, beta)
    assert not region_check.dwell_holds(norm.decay, norm.degree, dwell.samples - 1, beta)
    # the same two facts in 60-digit logarithms, independent of dwell_holds: N log(decay) <= 2d log(1 - beta); the
    # upward rounding of pow_upper (30 digits) could move N* only if the real threshold were within ~1e-29 of an integer
    log = lambda x: mpmath.log(mpmath.mpf(x.numerator) / x.denominator)
    with mpmath.workdps(60):  # local: a global precision would slow every later mpmath user of this worker
        assert dwell.samples * log(norm.decay) <= norm.degree * log(1 - beta)
        assert (dwell.samples - 1) * log(norm.decay) > norm.degree * log(1 - beta)


def test_a_norm_that_fails_its_own_check_fails_the_region(region):
    obj = copy.deepcopy(region.to_json())
    _sym(lambda o: o["norm"]["S"][0], 0, 0)(obj)
    obj["norm"]["sha256"] = from_json({**obj, "sha256": "0" * 64}).norm.sha256()
    obj["sha256"] = _rehash(obj)
    check = region_check.check(loads(json.dumps(obj)))
    assert not check.valid and not check.items["the norm certificate is exactly valid"]


#: what a reviewer reads of a valid check, in order (each name is the reason "fails: <name>" when it fails)
ITEM_NAMES = [
    "sha256 field matches the content",
    "sha256 is the expected one",
    "the norm's family is A_d of (k1, k2, Tc)",
    "the norm's interval is the rho box [a_min alpha_L, a_max alpha_U]",
    "directions are those of (reststep), (jumpdir)",
    "the norm certificate is exactly valid",
    "the norm contracts on the box: decay < 1",
    "|u| <= u_max on B at the four (s, alphahat) corners: k2^(2d) M_c <= u_max^(2d), exact SOS bounds",
    "|e| and |w| on B: exact SOS bounds",
    "reference step: b^(2d) V(e_1) <= 1",
    "regime jump: J^(2d) V(h) <= 1",
    "d-step: Dd^(2d) V(h) <= 1",
    "a-step at the worst rest x2",
    "x2 bound on B: (a_min X - max|d|)^(2d) >= M_w",
    "error bound on B: e_B^(2d) >= M_e",
    "action bound: u_bar <= u_max, u_bar^(2d) >= k2^(2d) M_c at the corners",
    "dwell: decay^N <= (1 - beta)^(2d)",
    "claims are the canonical ones of this norm and domain",
]


def test_the_items_of_a_valid_check_are_named_and_no_reason_is_given(region):
    check = region_check.check(region, expected_sha256=region.sha256())
    assert check.valid and check.reasons == () and list(check.items) == ITEM_NAMES and all(check.items.values())


def test_only_the_failing_items_are_reasons_and_each_bound_names_itself(region):
    """An error bound and a w bound with M = 0: exactly their item fails, and the reasons are "fails: <item>" followed
    by each bound's own reason under its name (the error bound's first)."""
    zero = LinearBound(F(0), region.error.W)
    cert = dataclasses.replace(region, error=zero, w=LinearBound(F(0), region.w.W), stored_sha256=None)
    check = region_check.check(cert)
    assert [name for name, ok in check.items.items() if not ok] == ["|e| and |w| on B: exact SOS bounds"]
    assert check.reasons[0] == "fails: |e| and |w| on B: exact SOS bounds"
    owners = [reason.split(": ", 1)[0] for reason in check.reasons[1:]]
    assert owners == sorted(owners) and set(owners) == {"error bound", "w bound"}  # the error bound's first
    assert {"error bound: M must be > 0", "w bound: M must be > 0"} <= set(check.reasons)
    only_w = region_check.check(dataclasses.replace(region, w=LinearBound(F(0), region.w.W), stored_sha256=None))
    assert only_w.reasons[1] == "w bound: M must be > 0" and all(r.startswith("w bound: ") for r in only_w.reasons[1:])


@pytest.mark.parametrize("decay", [F(1), F(3, 2)])
def test_a_norm_that_does_not_contract_fails_its_own_item(region, decay):
    cert = dataclasses.replace(region, norm=dataclasses.replace(region.norm, decay=decay), stored_sha256=None)
    check = region_check.check(cert)
    assert not check.valid and check.items["the norm contracts on the box: decay < 1"] is False


def _independent_V(norm, x):
    """V(T x) = z(y)^T Q z(y), y = T x, from the file's Q, basis and T (not certify's gram_form, value or image)."""
    y = [sum((F(t) * F(v) for t, v in zip(row, x)), F(0)) for row in norm.coordinates]
    z = [math.prod(F(yk) ** e for yk, e in zip(y, m)) for m in norm.basis]
    return sum(z[i] * F(norm.Q[i][j]) * z[j] for i in range(len(z)) for j in range(len(z)))


@pytest.mark.parametrize("which", ["region", "degree_two"])
def test_the_norm_values_against_an_independent_evaluation(request, which):
    """V(e_1) and V(h) exactly, N(h), N(e_2) and the x2 bound on B as 20-digit upper bounds of their 50-digit values
    (a root of another index, of another argument or to 16 digits shows)."""
    cert = request.getfixturevalue(which)
    vals = region_check.norm_values(cert.system, cert.domain, cert.norm, cert.w)
    Tc = cert.system.Tc
    assert vals.degree == cert.norm.degree
    assert vals.step == _independent_V(cert.norm, (1, 0, 0)) and vals.jump == _independent_V(cert.norm, (-Tc, 1, 1))
    with mpmath.workdps(50):
        mp = lambda x: mpmath.mpf(x.numerator) / x.denominator
        root = lambda x: mp(x) ** (mpmath.mpf(1) / vals.degree)

        def tight_above(bound, exact):  # the BOUND_DIGITS (20) digit value above exact
            assert mp(bound) >= exact and mp(bound) - exact < exact * mpmath.mpf(10) ** -18

        tight_above(vals.jump_norm, root(vals.jump))
        tight_above(vals.action_norm, root(_independent_V(cert.norm, (0, 1, 0))))
        a_min, d_max = cert.domain.a_range[0], cert.domain.d_abs_max
        tight_above(vals.x2_on_B, (root(cert.w.M) + mp(d_max)) / mp(a_min))


# independent re-check ---------------------------------------------------------------------------------
# independent re-check ---------------------------------------------------------------------------------
def _q(x):
    x = F(x)
    return sp.Rational(x.numerator, x.denominator)


def _positive_definite(M) -> bool:
    S = sp.Matrix([[_q(x) for x in row] for row in M])
    return all(S[:k, :k].det(method="bareiss") > 0 for k in range(1, S.rows + 1))


def test_independent_recheck_of_corners_claims_and_dwell(region):
    """Corner forms typed from the paper (cornerbound: u = k2 [alphahat k1, -s, s - alphahat] xi, s = 1/a), the
    jump direction h = [-Tc, 1, 1] (jumpdir), every SOS bound expanded by sympy, Grams definite by minors, the
    claims' inequalities in sympy rationals and the dwell inequality in 60-digit mpmath logarithms."""
    k1, k2, Tc, u_max = 10, 100, sp.Rational(1, 10000), 12000
    norm, n = region.norm, region.norm.degree
    y = sp.symbols("y0:3")
    T = sp.Matrix([[_q(x) for x in row] for row in norm.coordinates])
    z = sp.Matrix([sp.Mul(*[v**e for v, e in zip(y, m)]) for m in norm.basis])
    gram = lambda M: sp.expand((z.T * sp.Matrix([[_q(x) for x in row] for row in M]) * z)[0, 0])
    V = gram(norm.Q)
    corners = [(s, al) for s in (sp.Rational(10, 9), sp.Integer(10)) for al in (sp.Rational(1, 2), sp.Integer(12))]
    for (s, al), bound in zip(corners, region.corners):
        v = sp.Matrix([al * k1, -s, s - al])
        line = (T.inv().T * v).T * sp.Matrix(y)
        assert sp.expand(_q(bound.M) * V - line[0, 0] ** n - gram(bound.W)) == 0
        assert _positive_definite(bound.W) and k2**n * _q(bound.M) <= u_max**n
    at = lambda x: V.subs(dict(zip(y, T * sp.Matrix(x))), simultaneous=True)
    claims = region.claims
    assert _q(claims.reference_step) ** n * at([1, 0, 0]) <= 1
    assert _q(claims.regime_jump) ** n * at([-Tc, 1, 1]) <= 1
    assert (_q(claims.a_step) * 80) ** n * at([-Tc, 1, 1]) <= 1  # worst rest x2 = max|d| / a_min = 8 / 0.1
    root = lambda x: mpmath.mpf(sp.Rational(x).p) / sp.Rational(x).q
    with mpmath.workdps(60):  # local, as above
        N_h, N_e2 = (root(at(x)) ** (mpmath.mpf(1) / n) for x in ([-Tc, 1, 1], [0, 1, 0]))
        beta = root(_q(claims.dwell.jump_mass)) * N_h + root(_q(claims.dwell.gain_mass)) * root(Tc * u_max) * N_e2
        decay = root(_q(norm.decay))
        assert claims.dwell.samples * mpmath.log(decay) <= n * mpmath.log(1 - beta)  # gamma^N <= 1 - beta


@pytest.mark.slow  # slow: a float simulation of the recursion over every claim (about 9 s); the claims are proved
def test_the_claims_hold_in_a_float_simulation_of_the_recursion(region):
    """From a reference step of 0.99 b (and from a jump of 0.99 J along h), bang-bang and random switching of rho
    over the box: |u| stays below u_max at every corner and V(T xi) never grows (evidence, not proof)."""
    fam = PAPER.affine()
    A = lambda r: np.array([[float(a) + r * float(b) for a, b in zip(r0, r1)] for r0, r1 in zip(fam.A0, fam.A1)])
    lo, hi = (float(x) for x in DOMAIN.rho_box)
    corners = [np.array([al * 10, -s, s - al]) for s in (1 / 0.9, 10.0) for al in (0.5, 12.0)]
    rng = np.random.default_rng(0)
    starts = [
        np.array([0.99 * float(region.claims.reference_step), 0, 0]),
        0.99 * float(region.claims.regime_jump) * np.array([-1e-4, 1, 1]),
    ]
    for start in starts:
        for schedule in ("bang-bang", "random"):
            xi, level = start.copy(), float(region.lyapunov_float(start[:, None])[0])
            assert level <= 1
            for k in range(3000):
                r = (lo if (k // 3) % 2 else hi) if schedule == "bang-bang" else rng.uniform(lo, hi)
                xi = A(r) @ xi
                new = float(region.lyapunov_float(xi[:, None])[0])
                assert new <= level * (1 + 1e-9)  # float evaluation of a form of degree 6: relative noise ~1e-12
                level = new
                assert max(abs(100 * v @ xi) for v in corners) <= 12000


def test_the_float_lyapunov_function_is_the_certificates_exact_form(region):
    """lyapunov_float (what the greedy adversaries of the falsification read) is V(T xi) of the certificate: at
    rational states, in batches and alone, it equals the exact form evaluated in Fractions to float accuracy."""
    T, Q, basis = region.norm.coordinates, region.norm.Q, region.norm.basis
    V = {}
    for i, left in enumerate(basis):
        for j, right in enumerate(basis):
            m = tuple(a + b for a, b in zip(left, right))
            V[m] = V.get(m, 0) + Q[i][j]
    rng = np.random.default_rng(3)
    states = [[Fraction(int(x), 1000) for x in rng.integers(-2000, 2000, 3)] for _ in range(7)]
    states += [[Fraction(1), Fraction(0), Fraction(0)], [Fraction(-1, 10**4), Fraction(8), Fraction(8)]]

    def exact(xi):
        y = [sum(T[r][c] * xi[c] for c in range(3)) for r in range(3)]
        return sum(coeff * y[0] ** m[0] * y[1] ** m[1] * y[2] ** m[2] for m, coeff in V.items())

    batch = np.array([[float(x) for x in xi] for xi in states]).T
    values = region.lyapunov_float(batch)
    assert values.shape == (len(states),)
    for k, xi in enumerate(states):
        want = float(exact(xi))
        assert abs(values[k] - want) <= 1e-12 * abs(want), (k, values[k], want)
        alone = region.lyapunov_float(batch[:, k : k + 1])
        assert alone.shape == (1,) and abs(alone[0] - want) <= 1e-12 * abs(want)


def test_degree_two_is_the_ellipsoid_inside_this_kind():
    """On the tight clip (1/0.9, 10), whose box has a quadratic certificate, degree 2 of this kind is a valid
    regional certificate with the ellipsoid's claims shape (a reference step of order 1: u_0 = k2 k1 alpha_U b
    must stay below u_max, so b < 1.2); best_convex_region keeps the best valid degree."""
    tight = Domain.of(("0.1", "0.9"), ("0", "8"), ("10/9", "10"), "12000")
    result = region_solve.best_convex_region(PAPER, tight, degrees=(2,))
    assert result.valid and result.degree == 2 and result.certificate.norm.degree == 2
    assert 0.5 < result.certificate.claims.reference_step < F(12000, 100 * 10 * 10)
    assert region_check.check(result.certificate).valid


def test_the_action_claim_comes_from_the_worst_corner_whichever_it_is(region):
    """The solved corner bounds all sit at the limit (u_max/k2)^6.  With u_max = 13000 and corner 2's bound raised
    to 3M/2 (exact: 3M/2 V - l^6 = z^T (W + M/2 Q) z, still definite), corner 2 is the worst: the canonical action
    bound must come from it, and a claim from corner 0 alone is refused by the action item (a 'one corner' check
    in either place would accept a |u| bound below what corner 2 allows)."""

    system, norm = region.system, region.norm
    domain = Domain.of(region.domain.a_range, region.domain.d_range, region.domain.clip, "13000")
    M = region.corners[2].M
    assert all(b.M == M for b in region.corners)  # premise: the four bounds are equal
    W = tuple(tuple(w + M / 2 * q for w, q in zip(rw, rq)) for rw, rq in zip(region.corners[2].W, norm.Q))
    corners = region.corners[:2] + (LinearBound(3 * M / 2, W),) + region.corners[3:]
    d = region.claims.dwell
    budget = None if d is None else (d.jump_mass, d.gain_mass)
    claims = region_check.canonical_claims(system, domain, norm, corners, region.error, region.w, budget)
    assert claims.action_bound**6 >= system.k2**6 * (3 * M / 2)  # the worst corner, checked here
    # and rounded as every claim: the smallest six-digit decimal above k2 (3M/2)^(1/6) = 12000 (3/2)^(1/6) = 12838.96
    assert claims.action_bound == F(12839) and F(128389, 10) ** 6 < (3 * M / 2) * system.k2**6
    cert = ConvexRegionCertificate(system, domain, norm, corners, region.error, region.w, claims, region.directions)
    assert region_check.check(cert).valid
    low = dataclasses.replace(claims, action_bound=F(12000))  # k2 M^(1/6) = 12000: corner 0's bound
    check = region_check.check(dataclasses.replace(cert, claims=low))
    assert check.items["action bound: u_bar <= u_max, u_bar^(2d) >= k2^(2d) M_c at the corners"] is False


def test_the_first_candidate_the_exact_check_accepts_is_kept_whatever_the_status(solved):
    """One regional solve, not five: the paper's clip ends "optimal_inaccurate" and that candidate is certified."""
    result, seen = solved
    assert seen == ["optimal_inaccurate"] and result.status == "optimal_inaccurate"
    assert region_check.check(result.certificate).valid


#: a cheap regional problem for the attempt loop's own tests: degree 2 on the tight clip (one solve about 0.2 s)
TIGHT = Domain.of(("0.1", "0.9"), ("0", "8"), ("10/9", "10"), "12000")


def test_a_candidate_the_exact_check_refuses_is_followed_by_the_next_attempt(monkeypatch):
    exactify, calls = region_solve._exactify, []

    def first_refused(setup, candidate, *args):
        calls.append(candidate)
        return None if len(calls) == 1 else exactify(setup, candidate, *args)

    monkeypatch.setattr(region_solve, "_exactify", first_refused)
    result = solve_convex_region(PAPER, TIGHT, degree=2, objective="reference_step")
    assert len(calls) == 2 and calls[0] is not calls[1]
    assert result.valid and region_check.check(result.certificate).valid


def test_nothing_accepted_reports_the_first_failure_and_certifies_nothing(monkeypatch):
    from certify.engine.convex import solve

    monkeypatch.setattr(solve, "SOLVER_ATTEMPTS", solve.SOLVER_ATTEMPTS[:2])  # two refused attempts are enough
    monkeypatch.setattr(region_solve, "_exactify", lambda *args: None)
    result = solve_convex_region(PAPER, TIGHT, degree=2, objective="reference_step")
    assert not result.valid and result.certificate is None
    assert "failed the exact check" in result.status


# the dwell search on its own (exact, no solver): every input, not only the paper clip's --------------------------


def test_dwell_holds_at_its_boundaries():
    """gamma^N <= 1 - beta exactly: equality holds, beta >= 1 never does (also when (1 - beta)^(2d) > 0 for an even
    degree), N = 1 is the first window and N = 0 none."""
    assert region_check.dwell_holds(F(1, 2), 1, 1, F(1, 2))  # (1/2)^1 = (1 - 1/2)^1: equality counts
    assert not region_check.dwell_holds(F(1, 2), 1, 1, F(1, 2) + F(1, 10**30))
    assert not region_check.dwell_holds(F(1, 16), 2, 1, F(3, 2))  # (1 - 3/2)^2 = 1/4 >= 1/16, but beta >= 1
    assert not region_check.dwell_holds(F(1, 16), 2, 5, F(1))
    assert not region_check.dwell_holds(F(0), 2, 5, F(1))  # 0^5 <= (1 - 1)^2 = 0, but beta = 1 is no dwell
    assert not region_check.dwell_holds(F(1, 2), 1, 0, F(0))
    assert region_check.dwell_holds(F(1, 2), 1, 1, F(0)) and region_check.dwell_holds(F(1, 2), 2, 2, F(1, 2))


@settings(max_examples=60, deadline=None)
@given(
    decay=st.one_of(
        st.fractions(min_value=F(1, 10**6), max_value=F(999, 1000), max_denominator=10**6),
        st.integers(min_value=1, max_value=10**5).map(lambda k: 1 - F(1, 10**6 + k)),  # decay near 1: N ~ 1e6
    ),
    degree=st.sampled_from([1, 2, 4, 6]),
    beta=st.one_of(st.just(F(0)), st.fractions(min_value=0, max_value=F(999, 1000), max_denominator=10**4)),
)
def test_dwell_samples_is_the_least_N_that_holds(decay, degree, beta):
    """The least N >= 1 with dwell_holds, for any decay in (0, 1) (near 1 too), degree and beta in [0, 1): the
    galloping and the bisection may start anywhere, the answer is decided exactly at N and N - 1."""
    N = region_check.dwell_samples(decay, degree, beta)
    assert N is not None and N >= 1
    assert region_check.dwell_holds(decay, degree, N, beta)
    assert N == 1 or not region_check.dwell_holds(decay, degree, N - 1, beta)


def test_dwell_samples_refuses_what_has_no_dwell_and_honours_its_limit():
    assert region_check.dwell_samples(F(1, 2), 2, F(1)) is None  # beta >= 1
    assert region_check.dwell_samples(F(1), 2, F(0)) is None  # no contraction
    assert region_check.dwell_samples(F(0), 2, F(0)) is None  # decay must be > 0
    N = region_check.dwell_samples(F(99, 100), 2, F(1, 2))
    assert N == 138 and region_check.dwell_samples(F(99, 100), 2, F(1, 2), limit=N) == N  # (0.99^138 <= 1/4)
    assert region_check.dwell_samples(F(99, 100), 2, F(1, 2), limit=N - 1) is None


def test_jump_mass_bound_adds_both_masses_with_their_norms():
    """beta >= J N(h) + A Tc u_max N(e_2), rounded up: each term with its own norm and factors (values chosen so that
    a sum taken as a difference or a product as a quotient changes the result)."""
    system = NS(Tc=F(1, 10))
    domain = NS(u_max=F(20))
    values = NS(jump_norm=F(3, 7), action_norm=F(5, 11))
    beta = region_check.jump_mass_bound(system, domain, values, F(2), F(3))
    exact = 2 * F(3, 7) + 3 * F(1, 10) * 20 * F(5, 11)
    assert exact <= beta < exact + F(1, 10**19)  # 20 significant digits (BOUND_DIGITS) of a value in [1, 10)
    assert exact < beta  # the sum 6/7 + 30/11 has no finite decimal: the rounding is strict
    assert region_check.jump_mass_bound(system, domain, values, F(0), F(0)) == 0


@pytest.mark.parametrize("degree", [2, 6])
@pytest.mark.parametrize("offset", [-137, -20, -7, -2, -1, 0, 1, 2, 9, 1000, 10**5])
def test_dwell_samples_finds_the_least_N_from_any_float_seed(monkeypatch, degree, offset):
    """The float seed only says where the exact search starts: from far below, just below, at, just above and far
    above the least N (0.99^N <= (1/2)^degree: N = 138 at degree 2, 414 at degree 6, from 50-digit logarithms here)
    the galloping and bisection end at the same N."""
    with mpmath.workdps(50):
        expected = int(mpmath.ceil(degree * mpmath.log(mpmath.mpf(1) / 2) / mpmath.log(mpmath.mpf(99) / 100)))
    assert expected == {2: 138, 6: 414}[degree]
    monkeypatch.setattr(region_check, "_float_seed", lambda *_: max(1, expected + offset))
    assert region_check.dwell_samples(F(99, 100), degree, F(1, 2)) == expected


@pytest.mark.parametrize("seed", [1, 2, 5, 64])
def test_a_first_window_that_already_holds_is_found_from_any_seed(monkeypatch, seed):
    """beta = 0: N = 1 holds (decay^1 <= 1), so the answer is 1 whatever the seed (the search's failing end starts at
    0, not at 1, which it has not checked)."""
    monkeypatch.setattr(region_check, "_float_seed", lambda *_: seed)
    assert region_check.dwell_samples(F(1, 2), 2, F(0)) == 1


def test_a_limit_of_one_sample_is_honoured_whatever_the_seed(monkeypatch):
    """(1/2)^N <= 1/4 from N = 2 on: with a limit of 1 there is no dwell, though a seed of 2 already holds."""
    assert region_check.dwell_samples(F(1, 2), 1, F(3, 4)) == 2
    for seed in (1, 2, 3):
        monkeypatch.setattr(region_check, "_float_seed", lambda *_, s=seed: s)
        assert region_check.dwell_samples(F(1, 2), 1, F(3, 4), limit=1) is None


def test_a_decay_within_float_rounding_of_one_has_no_dwell_below_the_limit_and_no_crash():
    """decay = 1 - 10^-20 is 1.0 as a float: the seed is the limit (no log of 1 in a denominator) and the exact
    search decides that N > limit."""
    assert region_check.dwell_samples(1 - F(1, 10**20), 2, F(1, 2)) is None
    assert region_check.dwell_samples(1 - F(1, 10**20), 2, F(0)) == 1  # beta = 0: the first window already holds


# each claim's own exact test, apart from the canonical-claims comparison that would also catch it ----------------
def _claim_items(monkeypatch, **claims):
    """``region_check._claim_items`` on a duck-typed certificate of degree 2 whose norm values are chosen so that
    every boundary is exact: V(e_1) = 4, V(h) = 9, N(h) = 1/4, x2 at rest 3, a_min = 1/10, max|d| = 8, M_w = 4,
    M_e = 9, M_c = 4 at k2 = 2, u_max = 10, decay 1/2.  The canonical comparison is switched off (its own tests are
    elsewhere): each item must stand on its own."""
    vals = NS(degree=2, step=F(4), jump=F(9), jump_norm=F(1, 4), action_norm=F(1))
    monkeypatch.setattr(region_check, "norm_values", lambda *_: vals)
    monkeypatch.setattr(region_check, "canonical_claims", lambda *_, **__: None)
    given = dict(reference_step=F(1, 2), regime_jump=F(1, 3), d_step=F(1, 3), a_step=F(1, 9), x2_bound=F(100))
    given.update(error_bound=F(3), action_bound=F(4), dwell=None)
    given.update(claims)
    w_M, error_M, corner_M = given.pop("w_M", F(4)), given.pop("error_M", F(9)), given.pop("corner_M", F(4))
    x2_rest = given.pop("x2_rest", F(3))
    cert = NS(
        system=NS(k2=F(2), Tc=F(1, 10)),
        domain=NS(a_range=(F(1, 10), F(1)), d_abs_max=F(8), x2_rest_max=x2_rest, u_max=F(10)),
        norm=NS(decay=F(1, 2), degree=2),
        claims=NS(**given),
        w=NS(M=w_M),
        error=NS(M=error_M),
        corners=[NS(M=corner_M)] * 4,
    )
    items = region_check._claim_items(cert)
    assert items.pop("claims are the canonical ones of this norm and domain") is False  # switched off above
    return items


STEP, JUMP, D_STEP = "reference step: b^(2d) V(e_1) <= 1", "regime jump: J^(2d) V(h) <= 1", "d-step: Dd^(2d) V(h) <= 1"
A_STEP, X2 = "a-step at the worst rest x2", "x2 bound on B: (a_min X - max|d|)^(2d) >= M_w"
ERROR = "error bound on B: e_B^(2d) >= M_e"
ACTION = "action bound: u_bar <= u_max, u_bar^(2d) >= k2^(2d) M_c at the corners"
DWELL = "dwell: decay^N <= (1 - beta)^(2d)"


def test_every_claim_item_holds_at_its_exact_boundary(monkeypatch):
    items = _claim_items(monkeypatch)
    assert items == {STEP: True, JUMP: True, D_STEP: True, A_STEP: True, X2: True, ERROR: True, ACTION: True}
    zero_sizes = _claim_items(monkeypatch, reference_step=F(0), regime_jump=F(0), d_step=F(0), a_step=F(0))
    assert all(zero_sizes.values())  # a size of 0 is a (weak) claim, not a negative one


def test_bounds_of_zero_and_an_action_bound_below_one_hold(monkeypatch):
    """e_B = 0 with M_e = 0, u_bar = 0 with M_c = 0, and u_bar = 1/2 >= k2 sqrt(M_c) = 2 x 1/4 hold exactly."""
    assert _claim_items(monkeypatch, error_bound=F(0), error_M=F(0))[ERROR]
    assert _claim_items(monkeypatch, action_bound=F(0), corner_M=F(0))[ACTION]
    assert _claim_items(monkeypatch, action_bound=F(1, 2), corner_M=F(1, 16))[ACTION]
    assert not _claim_items(monkeypatch, action_bound=F(1, 2) - F(1, 10**6), corner_M=F(1, 16))[ACTION]


@pytest.mark.parametrize(
    ("claim", "value", "item"),
    [
        ("reference_step", F(1, 2) + F(1, 1000), STEP),  # 1.004: just above, far below 2
        ("reference_step", F(-1, 10), STEP),  # a negative size is no claim, although (-1/10)^2 V(e_1) <= 1
        ("regime_jump", F(1, 3) + F(1, 1000), JUMP),
        ("regime_jump", F(-1, 10), JUMP),
        ("d_step", F(1, 3) + F(1, 1000), D_STEP),
        ("d_step", F(-1, 10), D_STEP),
        ("a_step", F(1, 9) + F(1, 1000), A_STEP),
        ("a_step", F(-1, 100), A_STEP),
        ("a_step", None, A_STEP),  # no a-step claim although x2 at rest is 3
        ("x2_bound", F(99), X2),  # room 1.9: 3.61 < 4 (with +max|d| or a_max it would pass)
        ("error_bound", F(3) - F(1, 1000), ERROR),
        ("error_bound", F(-3), ERROR),  # (-3)^2 >= 9, but a negative bound is no claim
        ("action_bound", F(4) - F(1, 1000), ACTION),
        ("action_bound", F(11), ACTION),  # above u_max
    ],
)
def test_each_claim_item_fails_just_past_its_boundary(monkeypatch, claim, value, item):
    items = _claim_items(monkeypatch, **{claim: value})
    assert items[item] is False and all(ok for name, ok in items.items() if name != item)


def test_the_small_room_and_zero_edges_of_the_x2_and_a_step_items(monkeypatch):
    """room = a_min X - max|d| in (0, 1) (X = 85: room 1/2, M_w = 1/4) and room = 0 with M_w = 0 hold; no a-step claim
    holds exactly when x2 at rest is 0; an error bound of 0 holds when M_e = 0 is not below it."""
    assert _claim_items(monkeypatch, x2_bound=F(85), w_M=F(1, 4))[X2]
    assert _claim_items(monkeypatch, x2_bound=F(80), w_M=F(0))[X2]
    assert not _claim_items(monkeypatch, x2_bound=F(80))[X2]
    assert _claim_items(monkeypatch, a_step=None, x2_rest=F(0))[A_STEP]


def test_the_dwell_item_needs_the_x2_bound_and_the_least_window(monkeypatch):
    """beta = J N(h) = 2 x 1/4 = 1/2 with decay 1/2 at degree 2: (1/2)^N <= 1/4 from N = 2 on."""
    assert _claim_items(monkeypatch, dwell=NS(samples=2, jump_mass=F(2), gain_mass=F(0)))[DWELL]
    assert not _claim_items(monkeypatch, dwell=NS(samples=1, jump_mass=F(2), gain_mass=F(0)))[DWELL]
    assert not _claim_items(monkeypatch, dwell=NS(samples=2, jump_mass=F(2), gain_mass=F(0)), x2_bound=F(99))[DWELL]


@pytest.fixture(scope="module")
def degree_two():
    """A degree-2 certificate of this kind (the ellipsoid inside it) on the tight clip of test_certificate_fields."""
    tight = Domain.of(("1/10", "9/10"), ("0", "8"), ("10/9", "10"), "12000")
    result = solve_convex_region(SampledSystem.paper(), tight, degree=2)
    assert result.valid, result.status
    return result.certificate


def _six_digits(x: Fraction) -> bool:
    """x is a decimal of at most six significant digits."""
    e = int(mpmath.floor(mpmath.log10(mpmath.mpf(x.numerator) / x.denominator)))
    return (x * F(10) ** (5 - e)).denominator == 1


@pytest.mark.parametrize("which", ["region", "degree_two"])
def test_the_canonical_claims_are_six_digit_decimals_on_their_safe_side_and_tight(request, which):
    """Each claim against its exact value in 50-digit arithmetic (not certify's roots and roundings): sizes are the
    largest 6-digit decimal below V(e_1)^(-1/2d), V(h)^(-1/2d) and the jump over x2 at rest, bounds the smallest above
    (a_min X - ... within the BOUND_DIGITS roots).  At degree 2 a claim taken as a root of another degree shows."""
    cert = request.getfixturevalue(which)
    budget = None if cert.claims.dwell is None else (cert.claims.dwell.jump_mass, cert.claims.dwell.gain_mass)
    cl = region_check.canonical_claims(cert.system, cert.domain, cert.norm, cert.corners, cert.error, cert.w, budget)
    assert cl == cert.claims
    with mpmath.workdps(50):  # this test's precision only, not the process's
        vals = region_check.norm_values(cert.system, cert.domain, cert.norm, cert.w)
        n = vals.degree
        mp = lambda x: mpmath.mpf(x.numerator) / x.denominator
        ulp = lambda x: mpmath.mpf(10) ** (mpmath.floor(mpmath.log10(mp(x))) - 5)

        def below(claim, exact):  # the largest 6-digit decimal <= exact
            assert _six_digits(claim) and mp(claim) <= exact < mp(claim) + ulp(claim)

        def above(claim, exact, slack=0):  # the smallest 6-digit decimal >= exact (up to the 20-digit roots under it)
            assert _six_digits(claim) and mp(claim) >= exact and mp(claim) - ulp(claim) < exact * (1 + slack)

        below(cl.reference_step, mp(vals.step) ** (-mpmath.mpf(1) / n))
        below(cl.regime_jump, mp(vals.jump) ** (-mpmath.mpf(1) / n))
        assert cl.d_step == cl.regime_jump
        if cl.a_step is not None:
            below(cl.a_step, mp(cl.regime_jump) / mp(cert.domain.x2_rest_max))
        above(cl.x2_bound, mp(vals.x2_on_B))
        above(cl.error_bound, mp(cert.error.M) ** (mpmath.mpf(1) / n), slack=mpmath.mpf(10) ** -18)
        worst = max(mp(b.M) for b in cert.corners) ** (mpmath.mpf(1) / n)
        above(cl.action_bound, mp(cert.system.k2) * worst, slack=mpmath.mpf(10) ** -18)


_CLAIM_KEYS = "a_step, action_bound, d_step, dwell, error_bound, reference_step, regime_jump, x2_bound"
_NUMBER = "must be a finite decimal or fraction in ASCII digits"
#: one malformed document per reading rule: (edit, the error's first words)
MALFORMED_FILES = {
    "W not symmetric": (
        _set(["bounds", "w", "W", 0, 1], "7/3"),
        r"bounds\.w\.W must be symmetric: bounds\.w\.W\[1\]\[0\]",
    ),
    "bound M": (_set(["bounds", "error", "M"], "x"), rf"bounds\.error\.M {_NUMBER}"),
    "bound keys": (_set(["bounds", "w"], {"M": "1"}), r"bounds\.w must hold exactly M, W; found \['M'\]"),
    "bounds keys": (_set(["bounds"], {"w": 1}), r"bounds must hold exactly corners, error, w; found \['w'\]"),
    "claims extra key": (_set(["claims", "speed"], "1"), rf"claims must hold exactly {_CLAIM_KEYS}; found \['a_step'"),
    "claims a list": (_set(["claims"], [1]), rf"claims must hold exactly {_CLAIM_KEYS}; found list$"),
    "claim": (_set(["claims", "reference_step"], "x"), rf"claims\.reference_step {_NUMBER}"),
    "a_step": (_set(["claims", "a_step"], "x"), rf"claims\.a_step {_NUMBER}"),
    "dwell keys": (
        _set(["claims", "dwell"], {"samples": 5}),
        r"claims\.dwell must hold exactly gain_mass, jump_mass, samples",
    ),
    "samples 0": (_set(["claims", "dwell", "samples"], 0), r"claims\.dwell\.samples must be in \[1, 1e12\], got 0"),
    "samples 1e12+1": (
        _set(["claims", "dwell", "samples"], 10**12 + 1),
        r"claims\.dwell\.samples must be in \[1, 1e12\]",
    ),
    "samples 5/2": (
        _set(["claims", "dwell", "samples"], "5/2"),
        r"claims\.dwell\.samples must be an integer, got '5/2'",
    ),
    "samples 5.5": (_set(["claims", "dwell", "samples"], 5.5), r"claims\.dwell\.samples must be an integer"),
    "samples true": (
        _set(["claims", "dwell", "samples"], True),
        r"claims\.dwell\.samples must be an integer, got True",
    ),
    "jump_mass": (_set(["claims", "dwell", "jump_mass"], "x"), rf"claims\.dwell\.jump_mass {_NUMBER}"),
    "gain_mass": (_set(["claims", "dwell", "gain_mass"], "x"), rf"claims\.dwell\.gain_mass {_NUMBER}"),
    "system keys": (_set(["system"], {"k1": "10"}), r"system must hold exactly Tc, k1, k2; found \['k1'\]"),
    "system k2": (_set(["system", "k2"], "x"), rf"system\.k2 {_NUMBER}"),
    "a_range of 3": (
        _set(["domain", "a_range"], ["1", "2", "3"]),
        r"domain\.a_range must be a list of 2 exact numbers",
    ),
    "clip end": (_set(["domain", "clip"], ["x", "1"]), rf"domain\.clip\[0\] {_NUMBER}"),
    "u_max": (_set(["domain", "u_max"], "x"), rf"domain\.u_max {_NUMBER}"),
    "direction of 4": (
        _set(["directions", "reference_step"], ["1", "0", "0", "0"]),
        r"directions\.reference_step must be a list of 3",
    ),
    "domain keys": (
        _set(["domain"], {"u_max": "1"}),
        r"domain must hold exactly a_range, clip, d_range, u_max; found \['u_max'\]",
    ),
    "corner M": (_set(["bounds", "corners", 1, "M"], "x"), rf"bounds\.corners\[1\]\.M {_NUMBER}"),
    "direction entry": (_set(["directions", "regime_jump", 2], "x"), rf"directions\.regime_jump\[2\] {_NUMBER}"),
    "missing claims": (lambda o: o.pop("claims"), r"missing field 'claims'$"),
    "sha256 of 63 digits": (_set(["sha256"], "0" * 63), r"sha256 must be 64 lower-case hex digits"),
    "sha256 not hex": (_set(["sha256"], "X" * 64), r"sha256 must be 64 lower-case hex digits"),
    "sha256 upper case": (_set(["sha256"], "A" * 64), r"sha256 must be 64 lower-case hex digits"),
    "sha256 a number": (_set(["sha256"], 5), r"sha256 must be 64 lower-case hex digits"),
    "directions keys": (
        _set(["directions"], {"reference_step": ["1", "0", "0"]}),
        r"directions must hold exactly action_jump",
    ),
}


@pytest.mark.parametrize("name", sorted(MALFORMED_FILES))
def test_a_malformed_file_is_refused_naming_the_field(region, name):
    edit, message = MALFORMED_FILES[name]
    obj = copy.deepcopy(region.to_json())
    edit(obj)
    with pytest.raises(CertificateFormatError, match=f"^{message}"):
        loads(json.dumps(obj))


def test_the_edges_a_file_may_take(region, tmp_path):
    """A dwell of 1 and of 10^12 samples reads (the check decides whether it holds); meta may be absent; a file that
    is not JSON is named by its path, a text by the kind's name."""
    for samples in (1, 10**12):
        obj = copy.deepcopy(region.to_json())
        obj["claims"]["dwell"]["samples"] = samples
        assert loads(json.dumps(obj)).claims.dwell.samples == samples
    obj = copy.deepcopy(region.to_json())
    del obj["meta"]
    assert loads(json.dumps(obj)).meta == {} and loads(json.dumps(obj)) == region
    with pytest.raises(CertificateFormatError, match="^convex region certificate is not valid JSON"):
        loads("{")
    path = tmp_path / "ball.json"
    path.write_text("{", encoding="utf-8")
    with pytest.raises(CertificateFormatError, match=f"^{re.escape(str(path))} is not valid JSON"):
        load(path)


def test_meta_and_a_null_a_step_are_read_as_written(region):
    """meta is kept (not hashed) and an a-step claim of null (x2 at rest 0) reads as None, hashes and round-trips."""
    obj = copy.deepcopy(region.to_json())
    obj["meta"] = {"note": "reviewed", "runs": 3}
    assert loads(json.dumps(obj)).meta == {"note": "reviewed", "runs": 3}
    obj["claims"]["a_step"] = None
    obj["sha256"] = _rehash(obj)
    cert = loads(json.dumps(obj))
    assert cert.claims.a_step is None and cert.stored_sha256 == cert.sha256() == obj["sha256"]
    assert loads(json.dumps(cert.to_json())) == cert and cert.to_json()["claims"]["a_step"] is None


def test_the_canonical_claims_without_a_dwell_or_a_rest_x2(region):
    """A budget whose beta is >= 1 has no dwell (None, not a dwell of None samples); a domain without disturbance
    (x2 at rest 0) has no a-step claim, and every other claim is computed as before."""
    cert = region
    base = (cert.system, cert.domain, cert.norm, cert.corners, cert.error, cert.w)
    no_dwell = region_check.canonical_claims(*base, (F(10**6), F(0)))
    assert no_dwell.dwell is None and no_dwell == region_check.canonical_claims(*base)
    calm = Domain.of(("0.1", "0.9"), ("0", "0"), ("0.5", "12"), "12000")
    assert calm.x2_rest_max == 0
    claims = region_check.canonical_claims(cert.system, calm, *base[2:])
    assert claims.a_step is None and claims.reference_step == cert.claims.reference_step


def test_bound_form_and_the_line_in_norm_coordinates_against_sympy():
    """M V - (l^T y)^4 for a sparse V (x^4 + y^4: the power's mixed monomials are absent from V, so a default other
    than 0 for a missing monomial shows), and l = T^-T v for a T with no zero entry, both against sympy."""
    x, y = sp.symbols("x y")
    V = {(4, 0): F(1), (0, 4): F(1)}
    got = bound_form(V, F(3, 2), (F(1), F(-2)), 4)
    expected = sp.Poly(sp.Rational(3, 2) * (x**4 + y**4) - (x - 2 * y) ** 4, x, y)
    assert got == {m: F(int(c.p), int(c.q)) for m, c in expected.terms()}
    T_inverse = ((F(2), F(1)), (F(1, 3), F(5)))
    v = (F(7), F(-3))
    line = sp.Matrix([[2, 1], [sp.Rational(1, 3), 5]]).T * sp.Matrix([7, -3])
    assert in_coordinates(T_inverse, v) == tuple(F(int(c.p), int(c.q)) for c in line)


def test_a_bound_says_which_of_its_conditions_fails():
    """M = 0 is refused by its own reason (whatever W says), and a W that is not positive definite by its own."""
    V, basis = {(2, 0): F(1), (0, 2): F(1)}, ((1, 0), (0, 1))
    zero = bound_reasons(V, basis, LinearBound(F(0), ((F(0), F(0)), (F(0), F(0)))), (F(0), F(0)), 2, "corner 0")
    assert zero[0] == "corner 0: M must be > 0"
    # M V - (x)^2 = x^2 (M - 1) + M y^2 with M = 1/2: W = diag(-1/2, 1/2) reproduces it and is not > 0
    indefinite = LinearBound(F(1, 2), ((F(-1, 2), F(0)), (F(0), F(1, 2))))
    reasons = bound_reasons(V, basis, indefinite, (F(1), F(0)), 2, "w bound")
    assert reasons == ["w bound: W is not positive definite (lambda_min ~ -0.5)"]
