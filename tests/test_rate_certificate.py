"""The rate-bounded certificate file certify.rate/1: strict loading, the hash, a tamper test of every
field, `certify verify` on it, and an independent exact re-check written here (sympy, exact rationals:
the decrease condition at many exact pairs, and the symbolic leading minors on every piece)."""

from __future__ import annotations

import copy
import itertools
import json
from fractions import Fraction as F

import pytest
import sympy as sp

from certify.cli.app import main
from certify.engine import kinds
from certify.engine.rate import certificate as rate_file
from certify.engine.rate.check import check_rate_certificate
from certify.engine.rate.decide import certify_rate
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError
from certify.verdict import Verdict

rho_symbol = sp.Symbol("rho")


@pytest.fixture(scope="module")
def piecewise():
    """Paper gains, [0.1, 100.8] (beyond the quadratic and the switching frontier), |Delta rho| <= 1.9, two cells."""
    result = certify_rate(SampledSystem.paper(), "0.1", "100.8", "1.9", cells=2)
    assert result.verdict is Verdict.CERTIFIED
    return result.certificate


@pytest.fixture(scope="module")
def affine():
    """Paper gains, affine P(rho) = P0 + rho P1 on [0.1, 80] for arbitrary switching (delta = rho_U - rho_L)."""
    result = certify_rate(SampledSystem.paper(), "0.1", "80", "79.9", cells=1)
    assert result.verdict is Verdict.CERTIFIED
    return result.certificate


def _reload(obj) -> rate_file.RateCertificate:
    return rate_file.loads(json.dumps(obj))


def _rehashed(obj):
    """The object with its sha256 recomputed, as a careful forger would write it."""
    out = copy.deepcopy(obj)
    out["sha256"] = rate_file.from_json(copy.deepcopy(out)).sha256()
    return out


# ---------------------------------------------------------------------------------------------- the file
def test_round_trip_keeps_content_and_hash(piecewise, affine, tmp_path):
    for cert in (piecewise, affine):
        path = tmp_path / "cert.json"
        cert.dump(path)
        back = rate_file.load(path)
        assert back == cert and back.sha256() == cert.sha256() and back.sha256_matches is True
        assert json.loads(path.read_text())["schema"] == "certify.rate/1"
        assert check_rate_certificate(back).valid


def test_affine_file_stores_P0_and_P1(affine):
    doc = affine.to_json()
    assert doc["parametrisation"] == {"kind": "affine"} and len(doc["P"]) == 2
    P0, P1 = affine.matrices
    hi = affine.rho[1]
    assert affine.parametrisation.at(hi) == tuple(tuple(a + hi * b for a, b in zip(r0, r1)) for r0, r1 in zip(P0, P1))


def test_bare_numbers_and_strings_hash_alike(piecewise):
    doc = piecewise.to_json()
    doc["delta"] = F(19, 10)
    text = json.dumps(doc, default=str).replace('"19/10"', "1.9")
    assert rate_file.loads(text).sha256() == piecewise.sha256()


@pytest.mark.parametrize(
    "mutate, message",
    [
        (lambda o: o.pop("delta"), "missing field 'delta'"),
        (lambda o: o.__setitem__("schema", "certify.certificate/1"), "schema must be"),
        (lambda o: o.__setitem__("delta", "-1/10"), "delta must be >= 0"),
        (lambda o: o.__setitem__("delta", True), "exact rational"),
        (lambda o: o.__setitem__("coordinates", "eta"), "coordinates must be"),
        (lambda o: o["parametrisation"].__setitem__("kind", "polynomial"), "kind must be one of"),
        (lambda o: o["parametrisation"].__setitem__("kind", "affine"), "no grid"),
        (lambda o: o["parametrisation"].__setitem__("extra", 1), "unknown field"),
        (lambda o: o["parametrisation"].pop("grid"), "missing field 'parametrisation.grid'"),
        (lambda o: o["parametrisation"]["grid"].reverse(), "start at rho_L"),
        (lambda o: o["parametrisation"]["grid"].__setitem__(1, "200"), "strictly increasing"),
        (
            lambda o: o["parametrisation"].__setitem__("grid", ["1/10"] + [str(k) for k in range(1, 100)] + ["504/5"]),
            "2 to 65",
        ),
        (lambda o: o["P"].pop(), "must hold 3 matrices"),
        (lambda o: o["P"][0][0].__setitem__(1, "7"), "symmetric"),
        (lambda o: o["P"][0][1].__setitem__(1, "1e99999"), "exponent"),
        (lambda o: o.__setitem__("rho", ["100.8", "0.1"]), "lower < upper"),
        (lambda o: o["system"].__setitem__("Tc", "0"), "Tc"),
    ],
)
def test_malformed_files_are_refused_with_one_line(piecewise, mutate, message):
    obj = piecewise.to_json()
    mutate(obj)
    with pytest.raises(CertificateFormatError, match=message) as info:
        _reload(obj)
    assert "\n" not in str(info.value)


def test_strict_json_decoding(piecewise):
    text = json.dumps(piecewise.to_json())
    with pytest.raises(CertificateFormatError, match="duplicate key"):
        rate_file.loads(text.replace('"delta": "19/10"', '"delta": "19/10", "delta": "1/10"'))
    with pytest.raises(CertificateFormatError, match="finite"):
        rate_file.loads(text.replace('"delta": "19/10"', '"delta": NaN'))


# ---------------------------------------------------------------------------------------------- tampering
def _scaled(text: str, factor: F) -> str:
    return str(F(text) * factor)


def _scale_pair(obj, j, row, col, factor):
    """Scale a symmetric pair of entries of matrix j (symmetry kept, so the file still loads)."""
    obj["P"][j][row][col] = _scaled(obj["P"][j][row][col], factor)
    if row != col:
        obj["P"][j][col][row] = obj["P"][j][row][col]


TAMPERS = {
    "system.k1": lambda o: o["system"].__setitem__("k1", "11"),
    "system.k2": lambda o: o["system"].__setitem__("k2", "101"),
    "system.Tc": lambda o: o["system"].__setitem__("Tc", "1.1e-4"),
    "rho_U (and the last grid point)": lambda o: (
        o["rho"].__setitem__(1, "101"),
        o["parametrisation"]["grid"].__setitem__(-1, "101"),
    ),
    "rho_L (and the first grid point)": lambda o: (
        o["rho"].__setitem__(0, "0.01"),
        o["parametrisation"]["grid"].__setitem__(0, "0.01"),
    ),
    "delta": lambda o: o.__setitem__("delta", "2.5"),
    "delta (arbitrary switching)": lambda o: o.__setitem__("delta", "1000"),
    "grid point": lambda o: o["parametrisation"]["grid"].__setitem__(1, "40"),
    "P_0": lambda o: _scale_pair(o, 0, 2, 2, F(11, 10)),
    "P_1": lambda o: _scale_pair(o, 1, 1, 1, F(11, 10)),
    "P_2": lambda o: _scale_pair(o, 2, 0, 1, F(11, 10)),
}


@pytest.mark.parametrize("field", list(TAMPERS))
def test_tampered_field_is_caught(piecewise, field):
    obj = piecewise.to_json()
    TAMPERS[field](obj)
    stale = _reload(obj)  # the stored hash no longer matches the content
    assert stale.sha256_matches is False
    forged = _reload(_rehashed(obj))  # re-hashed: only mathematics can catch it
    assert forged.sha256_matches is True
    check = check_rate_certificate(forged)
    assert not check.valid and check.reasons


def test_tamper_of_the_non_mathematical_fields(piecewise):
    obj = piecewise.to_json()
    obj["meta"]["normalised_margin"] = 99.0  # informative only: not hashed, not read
    obj["sha256_covers"] = "whatever"
    assert _reload(obj).sha256_matches is True and check_rate_certificate(_reload(obj)).valid
    obj["sha256"] = "0" * 64  # the hash itself: reported (as for certify.certificate/1), never the verdict
    reloaded = _reload(obj)
    assert reloaded.sha256_matches is False and check_rate_certificate(reloaded).sha256_matches is False
    obj["note"] = "unknown"
    with pytest.raises(CertificateFormatError, match="unknown field 'note' in a certify.rate/1 file"):
        _reload(obj)


def test_a_smaller_delta_is_still_valid(piecewise):
    """Not a tamper: a certificate for delta certifies every smaller delta (fewer admissible sequences)."""
    obj = piecewise.to_json()
    for smaller in ("1.5", "0.01", "0"):
        obj["delta"] = smaller
        assert check_rate_certificate(_reload(obj)).valid


# ---------------------------------------------------------------------------------------------- certify verify
def test_certify_verify_dispatches_on_the_schema(piecewise, tmp_path, capsys):
    path = tmp_path / "rate.json"
    piecewise.dump(path)
    kind, cert = kinds.read(path)
    assert kind.schema == "certify.rate/1" and kinds.check(cert).valid
    assert main(["verify", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["valid"] is True and out["schema"] == "certify.rate/1" and out["sha256_matches"] is True
    obj = piecewise.to_json()
    TAMPERS["delta"](obj)
    path.write_text(json.dumps(_rehashed(obj)))
    assert main(["verify", str(path)]) == 1
    assert "INVALID" in capsys.readouterr().out
    obj["coordinates"] = "eta"
    path.write_text(json.dumps(obj))
    assert main(["verify", str(path)]) == 2


# ---------------------------------------------------------------------------------------------- independent exact re-check
def _rational(text) -> sp.Rational:
    x = F(text)
    return sp.Rational(x.numerator, x.denominator)


def _printed_Ad(system_doc, r):
    """(Ad) as printed in the paper, typed here on purpose (independent of certify.derived)."""
    k1, k2, Tc = (_rational(system_doc[k]) for k in ("k1", "k2", "Tc"))
    return sp.Matrix([[1, -Tc, 0], [Tc * k1 * k2 * r, 1 - Tc * k2, Tc * k2 * (1 - r)], [0, 1, 0]])


def _P_of(doc):
    """P(r) from the raw file: affine P0 + r P1, or the linear interpolation of the vertex values."""
    mats = [sp.Matrix([[_rational(e) for e in row] for row in M]) for M in doc["P"]]
    if doc["parametrisation"]["kind"] == "affine":
        lo, hi = (_rational(v) for v in doc["rho"])
        return [(lo, hi, lambda r: mats[0] + r * mats[1])]
    grid = [_rational(g) for g in doc["parametrisation"]["grid"]]
    return [(a, b, _interpolation(a, b, mats[j], mats[j + 1])) for j, (a, b) in enumerate(itertools.pairwise(grid))]


def _interpolation(a, b, A, B):
    return lambda r: A + (r - a) / (b - a) * (B - A)


def _P_at(cells, r):
    for a, b, P in cells:
        if a <= r <= b:
            return P(r)
    raise AssertionError(r)


def _leading_minors_positive(M) -> bool:
    return all(M[:k, :k].det() > 0 for k in (1, 2, 3))


def _recheck_points(doc, count: int):
    cells = _P_of(doc)
    lo, hi = (_rational(v) for v in doc["rho"])
    delta = _rational(doc["delta"])
    grid = [a for a, _, _ in cells] + [hi]
    for i in range(count + 1):
        r = lo + (hi - lo) * sp.Rational(i, count)
        window = (max(lo, r - delta), min(hi, r + delta))
        nexts = {window[0], window[1], (window[0] + 2 * window[1]) / 3} | {
            g for g in grid if window[0] <= g <= window[1]
        }
        for r_next in nexts:
            A = _printed_Ad(doc["system"], r)
            M = _P_at(cells, r) - A.T * _P_at(cells, r_next) * A
            assert _leading_minors_positive(M), (r, r_next)
        assert _leading_minors_positive(_P_at(cells, r))


def _recheck_pieces(doc):
    """Every piece between the breakpoints {g_j, g_j +- delta, rho_L + delta, rho_U - delta}, every admissible
    successor (rho + delta, rho - delta, a grid point within delta): the three leading minors of M(rho) are
    univariate polynomials, positive at the left end and without a root in the piece (sympy count_roots)."""
    cells = _P_of(doc)
    lo, hi = (_rational(v) for v in doc["rho"])
    delta = _rational(doc["delta"])
    grid = [a for a, _, _ in cells] + [hi]
    breaks = sorted(
        {b for b in itertools.chain(grid, (g + delta for g in grid), (g - delta for g in grid)) if lo <= b <= hi}
    )
    checked = 0
    for a, b in itertools.pairwise(breaks):
        successors = [g for g in grid if g - delta <= a and b <= g + delta]
        successors += [rho_symbol + delta] if b <= hi - delta else []
        successors += [rho_symbol - delta] if a >= lo + delta else []
        mid = (a + b) / 2
        P_here = next(P for c0, c1, P in cells if c0 <= mid <= c1)
        for s in successors:
            s_mid = s.subs(rho_symbol, mid) if isinstance(s, sp.Expr) else s
            P_next = next(P for c0, c1, P in cells if c0 <= s_mid <= c1)
            A = _printed_Ad(doc["system"], rho_symbol)
            M = (P_here(rho_symbol) - A.T * P_next(s) * A).applyfunc(sp.expand)
            for k in (1, 2, 3):
                minor = sp.Poly(sp.expand(M[:k, :k].det()), rho_symbol)
                assert minor.eval(a) > 0 and minor.count_roots(a, b) == 0, (a, b, s, k)
            checked += 1
    return checked


def test_independent_recheck_at_exact_points(piecewise, affine):
    _recheck_points(piecewise.to_json(), 40)
    _recheck_points(affine.to_json(), 20)


def test_independent_recheck_of_the_symbolic_minors(piecewise, affine):
    assert _recheck_pieces(piecewise.to_json()) >= 10
    assert _recheck_pieces(affine.to_json()) >= 2


def test_independent_recheck_catches_a_tampered_certificate(piecewise):
    obj = piecewise.to_json()
    TAMPERS["delta"](obj)
    with pytest.raises(AssertionError):
        _recheck_pieces(obj)


def test_the_exact_checker_loads_no_solver_and_no_sympy():
    import subprocess
    import sys

    code = (
        "import sys, json; import certify.engine.rate.check, certify.engine.rate.certificate; "
        "print(json.dumps(sorted(m for m in ('cvxpy', 'clarabel', 'sympy', 'matplotlib', 'flint') if m in sys.modules)))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_the_rate_check_stops_between_its_pieces_when_the_budget_is_spent(piecewise):
    """A file may ask for thousands of pieces: the check stops at its next checkpoint (each elimination row, each
    piece) once the command's budget is spent, and completes without one."""
    from certify.engine.budget import Budget, BudgetSpent

    with Budget(0).bounding(), pytest.raises(BudgetSpent):
        check_rate_certificate(piecewise)
    assert check_rate_certificate(piecewise).valid  # no budget active: the same check completes
