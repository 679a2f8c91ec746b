"""The CLI contract of `certify verify` and `certify interval`: exit codes, JSON fields, one-line errors."""

import json
from fractions import Fraction

import pytest
from _strategies import fractions
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from certify.cli.app import main
from certify.engine.supplied import paper_certificate


@pytest.fixture
def paper_file(tmp_path):
    path = tmp_path / "paper.json"
    paper_certificate().dump(path)
    return path


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_verify_valid_json(capsys, paper_file):
    code, out, _ = _run(capsys, "verify", str(paper_file), "--json")
    data = json.loads(out)
    assert code == 0 and data["valid"] is True
    assert len(data["endpoint_margins"]) == 2 and data["lambda_min_P"] > 0 and 0 < data["gamma"] < 1


def test_a_spent_budget_decides_nothing_and_writes_nothing_on_stdout(capsys, paper_file):
    """The check runs under --budget: spent at its first exact step, it ends inconclusive (exit 3, one line on
    stderr naming the flag), never valid; with the default budget the same file is valid."""
    code, out, err = _run(capsys, "verify", str(paper_file), "--budget", "1e-9")
    assert code == 3 and out == ""
    assert err.count("\n") == 1 and "inconclusive: budget of 1e-09 s spent" in err and "--budget" in err
    assert _run(capsys, "verify", str(paper_file))[0] == 0


def test_a_file_past_the_size_limit_decides_nothing_at_once(capsys, tmp_path):
    """A convex file whose Q (36 x 36) has 630 distinct 400-digit denominators passes the reader with its hash; its
    check once took 13 s (its 120 x 120 sibling 150-190 s and 1.3 GB past a 2-s budget).  It is refused by the size
    limit before any elimination: exit 3, one line naming the limit, nothing on stdout."""
    import time

    from certify.engine.convex.certificate import ConvexCertificate
    from certify.engine.convex.hessian import hessian_basis
    from certify.engine.sos.polynomial import monomial_basis

    n, degree = 8, 4
    m, h = len(monomial_basis(n, degree // 2)), len(hessian_basis(n, degree // 2))
    eye = lambda k: tuple(tuple(Fraction(int(i == j)) for j in range(k)) for i in range(k))
    Q = [list(row) for row in eye(m)]
    pairs = [(i, j) for i in range(m) for j in range(i + 1, m)]
    for k, (i, j) in enumerate(pairs):
        Q[i][j] = Q[j][i] = Fraction(1, 10**399 + 2 * k + 1)
    A = tuple(tuple(Fraction(int(i == j), 2) for j in range(n)) for i in range(n))
    cert = ConvexCertificate(degree=degree, coordinates=eye(n), Q=Q, H=eye(h), S=(eye(m),), matrices=(A,))
    path = tmp_path / "wide.json"
    path.write_text(json.dumps(cert.to_json()), encoding="utf-8")
    began = time.perf_counter()
    assert main(["verify", str(path)]) == 3
    assert time.perf_counter() - began < 10  # refused before the work, whatever the budget (default 120 s)
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1
    assert "the common denominator of a 36 x 36 matrix has more than 65536 bits" in err


@pytest.mark.parametrize("value", ["0", "-1", "x", "86401"])
def test_a_budget_that_is_no_time_is_bad_input(capsys, paper_file, value):
    with pytest.raises(SystemExit) as stop:  # argparse's own exit, as for every bad flag
        main(["verify", str(paper_file), "--budget", value])
    out, err = capsys.readouterr()
    assert stop.value.code == 2 and out == "" and "argument --budget: must be" in err


def test_verify_rejects_one_changed_entry(capsys, paper_file, tmp_path):
    obj = json.loads(paper_file.read_text())
    obj["P"][2][2] = str(int(obj["P"][2][2]) + 10**5)  # one entry, 0.7%: breaks an endpoint LMI
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(obj))
    code, out, _ = _run(capsys, "verify", str(bad))
    assert code == 1 and "INVALID" in out and "not positive definite at rho" in out


@pytest.mark.parametrize(
    "mutate",
    [
        lambda o: o.pop("P"),
        lambda o: o["P"][0].__setitem__(1, "1"),
        lambda o: o.__setitem__("rho", ["4", "0.1"]),
        lambda o: o.__setitem__("rho", ["0", "4"]),
        lambda o: o["P"][1].__setitem__(1, "nan"),
        lambda o: o["P"].pop(),
        # certify's one number syntax: ASCII decimal and rational digits only (these verified before)
        lambda o: o["system"].__setitem__("k1", "\uff11\uff10"),
        lambda o: o["system"].__setitem__("k2", "\u0661\u0660\u0660"),
        lambda o: o["system"].__setitem__("k1", "1_0"),
        lambda o: o["rho"].__setitem__(1, "\uff14"),
        lambda o: o["P"][0].__setitem__(0, str(o["P"][0][0]).replace("1", "\u0661", 1)),
    ],
    ids=[
        "missing P",
        "non-symmetric",
        "reversed",
        "rho_L=0",
        "NaN",
        "non-square",
        "k1-fullwidth",
        "k2-arabic-indic",
        "k1-underscore",
        "rho-fullwidth",
        "P-arabic-indic",
    ],
)
def test_verify_malformed_exits_2_with_one_line(capsys, paper_file, tmp_path, mutate):
    obj = json.loads(paper_file.read_text())
    mutate(obj)
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(obj))
    code, out, err = _run(capsys, "verify", str(bad))
    assert code == 2 and out == "" and err.count("\n") == 1 and err.startswith("certify verify: error:")


@pytest.mark.slow  # slow: the whole class ladder (quadratic, sos4, sos6, sos8) on the paper's gains (about 16 s); each class is tested fast on its own
def test_interval_json_for_the_paper(capsys, tmp_path):
    target = tmp_path / "cert.json"
    code, out, _ = _run(capsys, "interval", "--json", "--out", str(target))
    data = json.loads(out)
    assert code == 0
    for key in ("rho_L", "rho_U", "certificate", "frozen_interval", "refutation", "ranges"):
        assert key in data
    assert 4 < data["rho_U_float"] < data["frozen_interval"]["upper_float"]
    assert data["refutation"]["kind"] == "switching"
    # the refuted range starts above the certified one
    assert data["rho_U_float"] < data["refutation"]["rho_U_float"]
    # the classes tried, cheapest first, until the unknown zone is narrow: at most 5% of rho_U for the paper
    classes = [row["class"] for row in data["classes"]]
    assert classes[0] == "quadratic" and "sos6" in classes and data["class"] == classes[-1]
    assert data["ranges"]["unknown_percent"] <= 5 < data["classes"][0]["unknown_percent"]
    code, _, _ = _run(capsys, "verify", str(target))  # the written certificate is the best class's, checked exactly
    assert code == 0


def test_interval_class_selection(capsys):
    code, out, _ = _run(capsys, "interval", "--class", "quadratic", "--no-refute", "--json")
    data = json.loads(out)
    assert code == 0 and [r["class"] for r in data["classes"]] == ["quadratic"]
    assert data["certificate"]["schema"] == "certify.certificate/1" and 66.48 < data["rho_U_float"] < 66.49
    code, _, err = _run(capsys, "interval", "--class", "sos5")
    assert code == 2 and "--class 'sos5' is not a certificate class" in err


def test_interval_decides_a_refuted_interval(capsys):
    code, out, _ = _run(capsys, "interval", "--rho-hi", "100.8")
    assert code == 1 and "refuted" in out


@pytest.mark.parametrize(
    "argv,fragment",
    [
        (["--rho-lo", "0"], "--rho-lo"),
        (["--Tc", "nan"], "Tc"),
        (["--rho-hi", "0.05"], "--rho-hi must be > --rho-lo"),
        (["--k1", "-1"], "k1"),
        (["--Tc", "1e-999999"], "--Tc has decimal exponent"),
    ],  # exact arithmetic on a 10^6-digit integer would hang
)
def test_interval_bad_input(capsys, argv, fragment):
    code, out, err = _run(capsys, "interval", *argv)
    assert code == 2 and fragment in err and err.count("\n") == 1


@settings(
    max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow]
)
@given(
    st.sampled_from(["1e-6", "1e-5", "1e-4", "1e-3"]),
    fractions(min_value=Fraction(1, 20), max_value=Fraction(1, 2), max_denominator=100),
    st.sampled_from([(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]),
)
def test_perturbed_issued_certificates_are_rejected_by_verify(tmp_path, capsys, Tc, fraction_of_limit, entry):
    from certify.engine.decide import certify_interval
    from certify.engine.exact import check_matrix
    from certify.engine.frozen import frozen_interval
    from certify.engine.system import SampledSystem

    s = SampledSystem("10", "100", Tc)
    hi = Fraction(repr(frozen_interval(s).upper_float)) * fraction_of_limit
    result = certify_interval(s, "0.1", hi)
    assume(result.verdict == "certified")
    obj = result.certificate.to_json()
    i, j = entry
    P = [[Fraction(x) for x in row] for row in obj["P"]]
    # grow a perturbation of one symmetric entry pair until the exact check fails
    delta = abs(P[i][j]) * Fraction(1, 10**6) or Fraction(1, 10**12)
    while True:
        Q = [row[:] for row in P]
        Q[i][j] += delta
        Q[j][i] = Q[i][j]
        if not check_matrix(s, result.certificate.rho, Q).valid:
            break
        delta *= 2
    for label, matrix, expected in (("ok", P, 0), ("bad", Q, 1)):
        path = tmp_path / f"{label}.json"
        path.write_text(json.dumps({**obj, "P": [[str(x) for x in row] for row in matrix]}))
        code, out, _ = _run(capsys, "verify", str(path), "--json")
        assert code == expected and json.loads(out)["valid"] is (expected == 0)


def test_interval_lower_direction(capsys):
    code, out, _ = _run(capsys, "interval", "--lower", "--rho-hi", "4", "--no-refute", "--json")
    data = json.loads(out)
    assert code == 0 and data["mode"] == "lower" and 0 < data["rho_L_float"] < 0.1
    assert data["certificate"]["rho"][1] == "4"
    code, _, err = _run(capsys, "interval", "--lower")
    assert code == 2 and "--lower needs an upper end" in err


def test_interval_lower_direction_past_the_frozen_limit_is_refuted(capsys):
    # A_d(200) is not Schur (frozen limit 1009/10 for the paper gains): every [rho_L, 200] is refuted, exit 1
    code, out, _ = _run(capsys, "interval", "--lower", "--rho-hi", "200", "--json")
    data = json.loads(out)
    assert code == 1 and data["verdict"] == "refuted" and data["certificate"] is None
    assert data["refutation"] == {"kind": "frozen", "rho": "200"}
