"""No printed claim outgrows its proof: every "proved" sentence of ``certify region`` (and the deployed-loop items
of ``certify audit``) is parsed here and re-derived from the certificates in the output, in plain Fractions and
integer square roots written in this file (A_d typed from the paper, not from certify.derived).

Each proved sentence must match one of the templates below; a template extracts the printed numbers and checks
that each is implied by a certificate of the same output: a printed size is at most one the certificate proves,
a printed dwell time at least one it proves, and the dwell sentence's budget (a mass sum |Delta d| + X_E |Delta a|,
so a-changes too) is what the inequality of (dwell) is evaluated with, including the Tc Delta a u_(k-1) e_2 term
of (jumpdir).  A new proved sentence without a template fails the test.
"""

from __future__ import annotations

import json
import math
import re
from fractions import Fraction as F
from importlib import resources

import pytest
from cli_runner import run_in_process

import certify
from certify.engine import kinds

NUMBER = r"([0-9][0-9./e+-]*)"  # a decimal, or an exact p/q
#: digits of the integer square roots and rounded powers of the independent checks (far below every margin here)
DIGITS = 40


# ------------------------------------------------------------------------------------ independent arithmetic
def _sqrt_up(x: F) -> F:
    """A rational >= sqrt(x) (x >= 0), from an integer square root at DIGITS digits."""
    scale = 10**DIGITS
    n = -((-x.numerator * scale * scale) // x.denominator)  # ceil(x scale^2)
    r = math.isqrt(n)
    return F(r if r * r == n else r + 1, scale)


def _up(x: F) -> F:
    """x rounded up to DIGITS decimals (keeps the powers below short)."""
    scale = 10**DIGITS
    return F(-((-x.numerator * scale) // x.denominator), scale)


def _pow_up(x: F, n: int) -> F:
    """A rational >= x^n for 0 < x < 1 (repeated squaring, each product rounded up)."""
    result, base = F(1), x
    while n:
        if n & 1:
            result = _up(result * base)
        n >>= 1
        if n:
            base = _up(base * base)
    return result


def _mat(rows) -> list[list[F]]:
    return [[F(x) for x in row] for row in rows]


def _mul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def _T(A):
    return [list(col) for col in zip(*A)]


def _quad(P, v) -> F:
    return sum(v[i] * P[i][j] * v[j] for i in range(3) for j in range(3))


def _positive_definite(M) -> bool:
    """Sylvester: the three leading minors are > 0 (M symmetric)."""
    m1 = M[0][0]
    m2 = M[0][0] * M[1][1] - M[0][1] * M[1][0]
    m3 = (
        M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
        - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
        + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])
    )
    return m1 > 0 and m2 > 0 and m3 > 0


def _inverse_form(P, v) -> F:
    """v^T P^-1 v by Cramer's rule (adjugate / determinant)."""
    cof = [
        [
            (P[(i + 1) % 3][(j + 1) % 3] * P[(i + 2) % 3][(j + 2) % 3])
            - (P[(i + 1) % 3][(j + 2) % 3] * P[(i + 2) % 3][(j + 1) % 3])
            for j in range(3)
        ]
        for i in range(3)
    ]
    det = sum(P[0][j] * cof[0][j] for j in range(3))
    return sum(v[i] * cof[j][i] * v[j] for i in range(3) for j in range(3)) / det


def _A(k1: F, k2: F, Tc: F, rho: F):
    """(Ad), typed from the paper: xi = [e_k, w_k, w_{k-1}]."""
    return [[F(1), -Tc, F(0)], [Tc * k1 * k2 * rho, 1 - Tc * k2, Tc * k2 * (1 - rho)], [F(0), F(1), F(0)]]


class Region:
    """The fields of a certify.region/1 document, as Fractions."""

    def __init__(self, doc: dict):
        self.doc = doc
        s, d = doc["system"], doc["domain"]
        self.k1, self.k2, self.Tc = (F(s[k]) for k in ("k1", "k2", "Tc"))
        self.a_range = tuple(F(x) for x in d["a_range"])
        self.d_range = tuple(F(x) for x in d["d_range"])
        self.clip = tuple(F(x) for x in d["clip"])
        self.u_max = F(d["u_max"])
        self.P = _mat(doc["P"])
        self.g2 = F(doc["gamma_squared"])
        self.claims = doc["claims"]
        self.h = [-self.Tc, F(1), F(1)]  # (jumpdir)
        self.box = (self.a_range[0] * self.clip[0], self.a_range[1] * self.clip[1])

    def invariant_and_unsaturated(self) -> bool:
        """P > 0, P - A^T P A > 0 and g2 P - A^T P A > 0 (g2 < 1) at both box ends, |u| <= u_max at the corners."""
        if not (_positive_definite(self.P) and 0 < self.g2 < 1):
            return False
        for rho in self.box:
            A = _A(self.k1, self.k2, self.Tc, rho)
            APA = _mul(_T(A), _mul(self.P, A))
            if not _positive_definite([[self.P[i][j] - APA[i][j] for j in range(3)] for i in range(3)]):
                return False
            if not _positive_definite([[self.g2 * self.P[i][j] - APA[i][j] for j in range(3)] for i in range(3)]):
                return False
        limit = (self.u_max / self.k2) ** 2
        for s in (1 / self.a_range[1], 1 / self.a_range[0]):
            for alpha in self.clip:  # u = k2 v^T xi with v = [alpha k1, -s, s - alpha] (cornerbound)
                if _inverse_form(self.P, [alpha * self.k1, -s, s - alpha]) > limit:
                    return False
        return True

    def x2_bound_holds(self, X: F) -> bool:
        """|x2| <= X on E: x2 = (w - d)/a, so (a_min X - max|d|)^2 >= max_E w^2 = e_2^T P^-1 e_2."""
        room = self.a_range[0] * X - max(abs(x) for x in self.d_range)
        return room >= 0 and room**2 >= _inverse_form(self.P, [F(0), F(1), F(0)])

    def dwell_holds(self, samples: int, jump_mass: F, gain_mass: F) -> bool:
        """(dwell) with beta = J ||h||_P + A Tc u_max ||e_2||_P ((jumpdir)): gamma^N <= 1 - beta, bounded above."""
        beta = jump_mass * _sqrt_up(_quad(self.P, self.h)) + gain_mass * self.Tc * self.u_max * _sqrt_up(self.P[1][1])
        half = _pow_up(self.g2, samples // 2)
        gamma_n = half if samples % 2 == 0 else _up(half * _sqrt_up(self.g2))
        return beta < 1 and gamma_n <= 1 - beta


def _root_up(x: F, n: int) -> F:
    """A rational >= x^(1/n) (x >= 0), from an integer n-th root at DIGITS digits (Newton in integers)."""
    scale = 10**DIGITS
    target = -((-x.numerator * scale**n) // x.denominator)  # ceil(x scale^n)
    r = 1 << ((target.bit_length() + n - 1) // n)  # >= the root
    while True:
        s = ((n - 1) * r + target // r ** (n - 1)) // n
        if s >= r:
            break
        r = s
    while r**n < target:
        r += 1
    return F(r, scale)


class ConvexRegion:
    """The fields of a certify.convex-region/1 document, as Fractions: V(x) = z(T x)^T Q z(T x) of degree 2d."""

    def __init__(self, doc: dict):
        self.doc = doc
        s, d, norm = doc["system"], doc["domain"], doc["norm"]
        self.k2, self.Tc = F(s["k2"]), F(s["Tc"])
        self.a_range = tuple(F(x) for x in d["a_range"])
        self.d_range = tuple(F(x) for x in d["d_range"])
        self.clip = tuple(F(x) for x in d["clip"])
        self.u_max = F(d["u_max"])
        self.n = int(norm["degree"])  # the degree 2d of V
        self.T, self.Q, self.decay = _mat(norm["coordinates"]), _mat(norm["Q"]), F(norm["decay"])
        self.rho = tuple(F(x) for x in norm["rho"])
        self.claims = doc["claims"]
        self.bounds = {k: F(doc["bounds"][k]["M"]) for k in ("error", "w")}
        self.corners = [F(c["M"]) for c in doc["bounds"]["corners"]]
        self.h = [-self.Tc, F(1), F(1)]  # (jumpdir)
        self.box = (self.a_range[0] * self.clip[0], self.a_range[1] * self.clip[1])
        # the monomials of degree d in 3 variables, the order of certify's bases (graded, exponents descending)
        d2 = self.n // 2
        self.basis = [(i, j, d2 - i - j) for i in range(d2, -1, -1) for j in range(d2 - i, -1, -1)]

    def V(self, x) -> F:
        y = [sum(self.T[i][j] * F(x[j]) for j in range(3)) for i in range(3)]
        z = [y[0] ** a * y[1] ** b * y[2] ** c for a, b, c in self.basis]
        return sum(z[i] * self.Q[i][j] * z[j] for i in range(len(z)) for j in range(len(z)))

    def inside(self, size: F, x) -> bool:
        """size x lies in B = {V <= 1}: size^(2d) V(x) <= 1."""
        return F(size) ** self.n * self.V(x) <= 1

    def dwell_holds(self, samples: int, jump_mass: F) -> bool:
        """(dwell) on B for d-changes: beta = J N(h) < 1 and decay^N <= (1 - beta)^(2d), N(h) bounded above."""
        beta = jump_mass * _root_up(self.V(self.h), self.n)
        return beta < 1 and _pow_up(self.decay, samples) <= (1 - beta) ** self.n


def _checked(cert_doc: dict) -> object:
    """A certificate of any kind, re-read strictly and checked by certify's exact checker (the trust base)."""
    cert = kinds.KINDS[cert_doc["schema"]].from_json(json.loads(json.dumps(cert_doc)))
    assert kinds.check(cert).valid is True, cert_doc["schema"]
    return cert


# ----------------------------------------------------------------------------------------------- templates
def _clip_line(m, out):
    region = out["region"]
    assert (F(m[1]), F(m[2])) == region.clip and region.invariant_and_unsaturated()


def _rest_line(m, out):
    r = out["region"]
    b, J, Dd = F(m[1]), F(m[2]), F(m[3])
    hPh = _quad(r.P, r.h)
    assert b**2 * r.P[0][0] <= 1 and J**2 * hPh <= 1 and Dd**2 * hPh <= 1
    if m[4] is not None:  # an a-step at the worst rest state x2 = -d/a: |Delta w| = |Delta a| max|d| / a_min
        worst = max(abs(x) for x in r.d_range) / r.a_range[0]
        assert (F(m[4]) * worst) ** 2 * hPh <= 1


def _dwell_mass_line(m, out):
    """Every regime change of printed mass: the proof must budget sum |Delta a| = J / X_E, not 0."""
    r = out["region"]
    J, X, A_printed, N, seconds = F(m[1]), F(m[2]), F(m[3]), int(m[4]), F(m[5])
    assert r.x2_bound_holds(X) and A_printed <= J / X and seconds >= N * r.Tc
    assert r.dwell_holds(N, J, J / X), "the printed dwell needs more samples once a-changes use the budget"


def _dwell_d_line(m, out):
    r = out["region"]
    J, N, seconds = F(m[1]), int(m[2]), F(m[3])
    assert seconds >= N * r.Tc and r.dwell_holds(N, J, F(0))


def _convex_clip_line(m, out):
    """B is invariant and unsaturated: certify's exact checker (the trust base) on the printed clip and box; the
    norm's interval is the printed rho interval, which is the clip's box."""
    b = out["convex"]
    _checked(b.doc)
    c0, c1, degree, lo, hi = F(m[1]), F(m[2]), int(m[3]), F(m[4]), F(m[5])
    assert (c0, c1) == b.clip and degree == b.n and (lo, hi) == b.rho == b.box and b.decay < 1


def _convex_rest_line(m, out):
    b = out["convex"]
    step, J, Dd = F(m[1]), F(m[2]), F(m[3])
    assert b.inside(step, [1, 0, 0]) and b.inside(J, b.h) and b.inside(Dd, b.h)  # (reststep), (jumpdir)
    if m[4] is not None:  # an a-step at the worst rest x2 = -d/a enters along h with |Delta w| = |Delta a| max|d|/a_min
        worst = max(abs(x) for x in b.d_range) / b.a_range[0]
        assert b.inside(F(m[4]) * worst, b.h)


def _convex_bounds_line(m, out):
    """|x2| <= X: (a_min X - max|d|)^(2d) >= M_w; |e| <= E: E^(2d) >= M_e; |u| <= U: U^(2d) >= k2^(2d) M_c."""
    b = out["convex"]
    X, E, U = F(m[1]), F(m[2]), F(m[3])
    room = b.a_range[0] * X - max(abs(x) for x in b.d_range)
    assert room >= 0 and room**b.n >= b.bounds["w"] and E**b.n >= b.bounds["error"]
    assert U <= b.u_max and all(U**b.n >= b.k2**b.n * M for M in b.corners)


def _convex_dwell_line(m, out):
    b = out["convex"]
    J, N, seconds = F(m[1]), int(m[2]), F(m[3])
    assert seconds >= N * b.Tc and b.dwell_holds(N, J)


def _box_line(m, out):
    lo, hi, c0, c1, a0, a1 = (F(x) for x in m.groups())
    dom = out["domain"]
    assert (c0, c1) == dom["clip"] and (a0, a1) == dom["a_range"]
    assert (lo, hi) == (a0 * c0, a1 * c1)  # exact: the next sentence certifies "that box"


def _box_certified_line(m, out):
    box = out["box"]
    cert = _checked(box["certificate"])
    lo, hi = (F(x) for x in box["rho_box"])
    assert tuple(cert.rho) == (lo, hi) or (cert.rho[0] <= lo and hi <= cert.rho[1])
    degree = getattr(cert, "degree", None)
    assert (m[1] if m[1] else "quadratic") == ("quadratic" if degree is None else f"sos{degree}")
    assert F(box["a_range"][0]) * F(box["clip"][0]) == lo and F(box["a_range"][1]) * F(box["clip"][1]) == hi


def _protected_line(m, out):
    a_lo, a_hi, n = F(m[1]), F(m[2]), int(m[3])
    prot = out["protected"]
    alpha_L, alpha_U = (F(x) for x in prot["clip"])
    links = sorted(((F(k["a"][0]), F(k["a"][1]), k) for k in prot["links"]), key=lambda x: x[0])
    assert len(links) == n and links[0][0] <= a_lo and a_hi <= links[-1][1]
    for (lo, hi, link), nxt in zip(links, [*links[1:], None]):
        cert = _checked(link["certificate"])
        assert cert.rho[0] <= lo * alpha_L and hi * alpha_U <= cert.rho[1]
        assert nxt is None or nxt[0] <= hi  # contiguous: every a between a_lo and a_hi lies in a link


def _recommended_line(m, out):
    c0, c1, M = F(m[1]), F(m[2]), F(m[3])
    a0, a1 = out["domain"]["a_range"]
    rec = out["recommended"]
    assert (c0, c1) == tuple(F(x) for x in rec["clip"]) and c0 <= 1 / a1 and 1 / a0 <= c1
    assert c0 >= 1 / (a1 * M) and c1 <= M / a0  # the balanced clip of M, rounded inwards
    cert = _checked(rec["box"]["certificate"])
    assert cert.rho[0] <= a0 * c0 and a1 * c1 <= cert.rho[1]


def _scenario_line(m, out):
    inside = [s for s in out["scenarios"] if s["verdict"] == "inside the theorem"]
    assert (int(m[1]), int(m[2])) == (len(inside), len(out["scenarios"]))


def _residual_line(m, out):
    pytest.fail("the configs of this test declare no residuals; add an independent check with them")


TEMPLATES = (
    (
        r"With clip \(" + NUMBER + ", " + NUMBER + r"\): every trajectory starting in E = \{xi\^T P xi <= 1\} stays "
        r"in E and never saturates, for any alphahat sequence in the clip and a, d constant \(regional "
        r"certificate, exact\)\.",
        _clip_line,
    ),
    (
        r"At rest: reference steps \|Delta r\| <= " + NUMBER + r", regime changes \|Delta w\| <= " + NUMBER + r" "
        r"along h = \[-Tc, 1, 1\], d-steps \|Delta d\| <= " + NUMBER + r"(?:, a-steps \|Delta a\| <= " + NUMBER + r" "
        r"at the worst rest x2)? never saturate\.",
        _rest_line,
    ),
    (
        r"Regime changes of mass sum \|Delta d\| \+ X_E \|Delta a\| <= " + NUMBER + r" \(X_E = " + NUMBER + r", so sum "
        r"\|Delta a\| <= " + NUMBER + r"\) per window of N\* = (\d+) samples \(" + NUMBER + r" s\) from rest keep xi "
        r"in E: no saturation\.",
        _dwell_mass_line,
    ),
    (
        r"Changes of d of sum \|Delta d\| <= "
        + NUMBER
        + r", a held constant, per window of N\* = (\d+) samples \("
        + NUMBER
        + r" s\) from rest keep xi in E: no saturation\.",
        _dwell_d_line,
    ),
    (
        r"rho = a alphahat lies in \["
        + NUMBER
        + ", "
        + NUMBER
        + r"\] for every network and input \(clip \("
        + NUMBER
        + ", "
        + NUMBER
        + r"\), a in \["
        + NUMBER
        + ", "
        + NUMBER
        + r"\]\)\.",
        _box_line,
    ),
    (
        r"(?:Theorem 1 holds on that box|every rho sequence in that box is uniformly exponentially stable \((sos\d):"
        r" a degree-\d polynomial Lyapunov function, the vertex JSR argument\)): assumption \(1\) is satisfied by "
        r"construction\.",
        _box_certified_line,
    ),
    (
        r"The given clip keeps \[a alpha_L, a alpha_U\] in a certified interval for every constant a in \["
        + NUMBER
        + ", "
        + NUMBER
        + r"\] \((\d+) certified links\)\.",
        _protected_line,
    ),
    (
        r"The recommended clip \(" + NUMBER + ", " + NUMBER + r"\) contains \[1/a_max, 1/a_min\] and its box is "
        r"certified \(balanced margin M = " + NUMBER + r", the widest the search certified\)\.",
        _recommended_line,
    ),
    (r"(\d+) of (\d+) scenario cases lie inside the theorem \(with the analysed clip\)\.", _scenario_line),
    (r"With the \(g\) residuals of the config, .*", _residual_line),
    (
        r"With clip \(" + NUMBER + ", " + NUMBER + r"\): every trajectory starting in B = \{N\(xi\) <= 1\}, the unit "
        r"ball of a degree-(\d+) sos-convex norm contracting at every rho in \[" + NUMBER + ", " + NUMBER + r"\], "
        r"stays in B and never saturates, for any alphahat sequence in the clip and a, d constant \(convex regional "
        r"certificate, exact\)\.",
        _convex_clip_line,
    ),
    (
        r"At rest, into B: reference steps \|Delta r\| <= "
        + NUMBER
        + r", regime changes \|Delta w\| <= "
        + NUMBER
        + r" along h = \[-Tc, 1, 1\], d-steps \|Delta d\| <= "
        + NUMBER
        + r"(?:, a-steps \|Delta a\| <= "
        + NUMBER
        + r" at the worst rest x2)? never saturate\.",
        _convex_rest_line,
    ),
    (r"On B: \|x2\| <= " + NUMBER + r", \|e\| <= " + NUMBER + r", \|u\| <= " + NUMBER + r"\.", _convex_bounds_line),
    (
        r"Changes of d of sum \|Delta d\| <= "
        + NUMBER
        + r", a held constant, per window of N\* = (\d+) samples \("
        + NUMBER
        + r" s\) from rest keep xi in B: no saturation\.",
        _convex_dwell_line,
    ),
)


def _check_proved(lines: list[str], out: dict) -> None:
    for line in lines:
        matches = [(re.fullmatch(p, line), check) for p, check in TEMPLATES]
        matches = [(m, check) for m, check in matches if m]
        assert len(matches) == 1, f"no derivation for the proved sentence: {line!r}"
        m, check = matches[0]
        check(m, out)


def _region_text_and_document(out, *argv: str) -> dict:
    """``certify region ARGV --fast --out OUT`` printed as text: its document (OUT/deployed_loop.json, the one --json
    prints: tests/test_region_cli.py), its exit code and its stdout lines (``text``)."""
    code, stdout, _ = run_in_process(["region", *argv, "--fast", "--out", str(out)], out.parent, timeout=120)
    doc = json.loads((out / "deployed_loop.json").read_text(encoding="utf-8"))
    return {**doc, "exit_code": code, "text": stdout.splitlines()}


def _context(doc: dict) -> dict:
    """What the templates check against, taken from the command's own JSON only."""
    full = doc["deployed_loop"]
    dom = full["domain"]
    return {
        "region": None if doc["certificate"] is None else Region(doc["certificate"]),
        "convex": None
        if not (doc["convex_region"] or {}).get("valid")
        else ConvexRegion(doc["convex_region"]["certificate"]),
        "domain": {k: tuple(F(x) for x in dom[k]) for k in ("clip", "a_range")},
        "box": full["rho_box"],
        "protected": full["protected_a_range"],
        "recommended": full["recommended_clip"],
        "scenarios": full["scenarios"],
    }


# paper_region (tests/conftest.py): the paper's clip (0.5, 12): sos6 box, the convex region on the given clip, the
# ellipsoid on the recommended clip


@pytest.fixture(scope="module")
def tight_region(tmp_path_factory) -> dict:
    # a quadratic box: every assumption proved for the given clip
    return _region_text_and_document(tmp_path_factory.mktemp("tight") / "o", "--clip", "10/9", "10")


@pytest.mark.parametrize("which", ["paper_region", "tight_region"])
def test_every_proved_sentence_of_certify_region_is_implied_by_a_certificate_in_its_output(which, request):
    doc = request.getfixturevalue(which)
    assert doc["proved"] and doc["certificate"] is not None
    _check_proved(doc["proved"], _context(doc))


def test_the_paper_clip_is_certified_on_a_convex_invariant_set_and_every_sentence_of_it_is_derived(paper_region):
    """The verdict for the paper's own clip rests on the convex region; each of its four sentences is printed and
    re-derived (a missing sentence or a printed size above the certificate's fails)."""
    doc = paper_region
    assert doc["exit_code"] == 0 and doc["verdict"] == "certified" and "B (the unit ball" in doc["reason"]
    assert doc["regional_kind"] == "certify.convex-region/1"
    convex = _context(doc)["convex"]
    assert convex is not None and convex.clip == (F(1, 2), F(12))
    printed = [line for line in doc["proved"] if "into B" in line or "in B" in line or line.startswith("On B")]
    assert len(printed) == 4
    claims = doc["convex_region"]["certificate"]["claims"]
    assert doc["convex_region"]["reference_step"] == claims["reference_step"]
    assert doc["convex_region"]["dwell"]["samples"] == claims["dwell"]["samples"]


def test_the_convex_templates_refuse_a_size_the_certificate_does_not_prove(paper_region):
    """The re-derivations can fail: the printed reference step raised by 1% (the claims have 6 digits and sit within
    1e-5 of their exact limits, rounded down), a dwell time one sample short of the one the check needs."""
    out = _context(paper_region)
    b = out["convex"]
    step = F(b.claims["reference_step"])
    assert b.inside(step, [1, 0, 0]) and not b.inside(step * F(101, 100), [1, 0, 0])
    N = b.claims["dwell"]["samples"]
    assert b.dwell_holds(N, F(8)) and not b.dwell_holds(N * 99 // 100, F(8))


def test_the_dwell_claim_budgets_the_a_changes_its_sentence_admits(tight_region):
    """(jumpdir)'s Tc Delta a u_(k-1) e_2 term: a mass sum |Delta d| + X_E |Delta a| <= J allows sum |Delta a| up
    to J / X_E, and the certificate's dwell claim must budget that (gain_mass >= J / x2_bound)."""
    claims = tight_region["certificate"]["claims"]
    dwell = claims["dwell"]
    assert F(dwell["gain_mass"]) * F(claims["x2_bound"]) >= F(dwell["jump_mass"]) > 0
    region = Region(tight_region["certificate"])
    J, N = F(dwell["jump_mass"]), dwell["samples"]
    assert region.dwell_holds(N, J, F(dwell["gain_mass"]))
    assert not region.dwell_holds(N - 1, J, J / F(claims["x2_bound"]))  # N is the least (to this test's rounding)


def test_the_text_output_prints_the_same_proved_sentences(tight_region):
    text = [line[len("proved    ") :] for line in tight_region["text"] if line.startswith("proved ")]
    assert text and text == tight_region["proved"]


def test_the_audit_deployed_loop_items_are_implied_by_the_certificates(paper_audit):
    """The paper's clip (0.5, 12): (2) and (3) from the convex regional certificate, each number re-derived."""
    deployed = paper_audit.engine.deployed
    assert paper_audit.deployment == "deployed loop: certified on the declared domain"
    convex = ConvexRegion(deployed.convex_certificate.to_json())
    _checked(convex.doc)
    out = {"convex": convex}
    saturation = paper_audit.item("assumption.saturation").detail
    m = re.search(
        r"never saturates \(\|u\| <= " + NUMBER + r"\); at rest: reference steps <= " + NUMBER + r", regime jumps "
        r"\|Delta w\| <= "
        + NUMBER
        + r" along \[-Tc, 1, 1\], d-steps <= "
        + NUMBER
        + r", a-steps <= "
        + NUMBER
        + r" \(convex regional certificate certify.convex-region/1, exact\)",
        saturation,
    )
    assert m is not None, saturation
    assert F(m[1]) == convex.u_max and convex.clip == deployed.domain.clip
    _convex_rest_line([None, m[2], m[3], m[4], m[5]], out)
    regimes = paper_audit.item("assumption.regimes").detail
    sentence = re.search(r"changes of d .*? from rest keep xi in B: no saturation", regimes)
    assert sentence is not None, regimes
    line = "C" + sentence[0][1:] + "."
    m = re.fullmatch(TEMPLATES[-1][0], line)
    assert m is not None, line
    _convex_dwell_line(m, out)
    rho = paper_audit.item("assumption.rho").detail
    m = re.search(r"puts rho = a alphahat in \[" + NUMBER + ", " + NUMBER + r"\]", rho)
    box = deployed.box
    assert m is not None and (F(m[1]), F(m[2])) == box.box == convex.box  # exact: "that box is certified" follows
    cert = _checked(box.result.certificate.to_json())
    assert cert.rho[0] <= box.box[0] and box.box[1] <= cert.rho[1]
    assert f"({'quadratic' if getattr(cert, 'degree', None) is None else f'sos{cert.degree}'}, exact)" in rho


def test_the_audit_of_a_quadratic_box_states_the_ellipsoid_claims(tmp_path):
    """A clip whose box has a quadratic certificate: (2) and (3) from the ellipsoid E, each number re-derived."""
    paper = (resources.files("certify.audits") / "paper.toml").read_text(encoding="utf-8")
    assert 'clip = ["0.5", "12"]' in paper
    for name in ("paper_P.json",):  # the files the config names, beside it
        (tmp_path / name).write_text((resources.files("certify.audits") / name).read_text(encoding="utf-8"))
    config = tmp_path / "tight.toml"
    config.write_text(paper.replace('clip = ["0.5", "12"]', 'clip = ["10/9", "10"]'), encoding="utf-8")
    result = certify.audit(config)
    assert result.deployment == "deployed loop: certified on the declared domain"
    deployed = result.engine.deployed
    region = Region(deployed.certificate.to_json())
    out = {"region": region}
    saturation = result.item("assumption.saturation").detail
    m = re.search(
        r"never saturates \(\|u\| <= " + NUMBER + r"\); at rest: reference steps <= " + NUMBER + r", regime jumps "
        r"\|Delta w\| <= " + NUMBER + r" along \[-Tc, 1, 1\], d-steps <= " + NUMBER + r" \(regional certificate",
        saturation,
    )
    assert m is not None, saturation
    assert F(m[1]) == region.u_max and region.invariant_and_unsaturated()
    _rest_line([None, m[2], m[3], m[4], None], out)
    regimes = result.item("assumption.regimes").detail
    sentence = re.search(r"regime changes of mass .*? from rest keep xi in E: no saturation", regimes)
    assert sentence is not None, regimes
    m = re.fullmatch(TEMPLATES[2][0], "R" + sentence[0][1:] + ".")
    assert m is not None
    _dwell_mass_line(m, out)


def test_a_dwell_claim_prints_only_the_budget_it_proves():
    from certify.engine.region.certificate import DwellClaim

    X, Tc = F(198559, 1000), F(1, 10000)
    d_only = DwellClaim(100, F(8), F(0)).statement(X, Tc)
    full = DwellClaim(100, F(8), F(8) / X).statement(X, Tc)
    partial = DwellClaim(100, F(8), F(8) / X / 2).statement(X, Tc)
    assert re.fullmatch(TEMPLATES[3][0], d_only) and not re.fullmatch(TEMPLATES[2][0], d_only)
    assert re.fullmatch(TEMPLATES[2][0], full)
    assert not any(re.fullmatch(p, partial) for p, _ in TEMPLATES[2:4])  # both conditions, spelled out
    assert "sum |Delta a| <= 0.0201451" in partial  # (8/198.559)/2 = 0.02014514..., rounded down
    assert DwellClaim(100, F(8), F(8) / X - F(1, 10**30)).covers_a_changes(X) is False
