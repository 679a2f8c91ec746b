"""Issue 19's "Done when": a 4-state and a 6-state system, from a file and from python-control, through the CLI.

``certify interval --system FILE`` (the ladder, ``--class``, ``--delta``, ``--rho``, ``--lower``, ``--out``),
``certify verify`` and ``certify jsr FILE``, checked against answers derived independently of certify
(tests/general_systems.py):

* FOUR = rotation block + golden pair: the rotation is Schur for rho in (-6, 2) with P = I; the golden pair's two
  vertices A(0), A(1) are Schur but A(1) A(0) has spectral radius alpha^2 phi^2 > 1 and the JSR of {A(0), A(1)} is
  alpha phi (Jungers 2009), so [0, 1] is refuted for arbitrary switching while every frozen A(rho) is Schur;
* SIX = the paper's loop + a rotation + a scalar: the block-diagonal reach is the smallest block's, the paper's
  66.4827 from rho_L = 0.1 (its own path), and the paper block's switching witness refutes from 100.46.
"""

from __future__ import annotations

import importlib
import json
import math
from fractions import Fraction as F
from pathlib import Path

import mpmath
import numpy as np
import pytest
from _lazy import Lazy
from general_systems import ALPHA, FOUR, FOUR_FROZEN, FOUR_JSR_01, PHI, SIX

from certify.cli.app import main
from certify.engine import interval
from certify.engine.affine import AffineSystem
from certify.engine.frozen import frozen_schur_exact
from certify.engine.system import SampledSystem
from certify.engine.system_file import load_system
from certify.engine.witness.structured import confirm_witness_json

# python-control on first use: collecting this file in every pytest worker need not import it (about 1 s)
control = Lazy(lambda: importlib.import_module("control"))


def _write(tmp_path, system: AffineSystem, name: str, **extra) -> str:
    path = tmp_path / name
    path.write_text(json.dumps({**system.to_json(), "name": system.name, **extra}), encoding="utf-8")
    return str(path)


def _toml(tmp_path, system: AffineSystem, name: str) -> str:
    rows = lambda M: "[" + ", ".join("[" + ", ".join(f'"{x}"' for x in row) + "]" for row in M) + "]"
    doc = system.to_json()
    path = tmp_path / name
    path.write_text(f"A0 = {rows(doc['A0'])}\nA1 = {rows(doc['A1'])}\n", encoding="utf-8")
    return str(path)


def _run(capsys, *argv) -> tuple[int, dict]:
    code = main([*argv, "--json"])
    return code, json.loads(capsys.readouterr().out)


def _statespace(system: AffineSystem, rho: int) -> control.StateSpace:
    """The frozen system at rho as python-control holds it: float matrices, dt = 1e-4 (B, C, D placeholders)."""
    n = system.n
    A = np.array([[float(x) for x in row] for row in system.A_exact(rho)])  # each exact entry to its nearest float
    return control.ss(A, np.ones((n, 1)), np.ones((1, n)), [[0.0]], 1e-4)


def mp_radius(system, blocks, dps: int = 60) -> mpmath.mpf:
    """max |eig| of the witness product from the exact entries, with mpmath (independent of the ball arithmetic)."""
    with mpmath.workdps(dps):
        product = mpmath.eye(system.n)
        for rho, n in blocks:
            r = F(rho)
            A = mpmath.matrix([[mpmath.mpf(x.numerator) / x.denominator for x in row] for row in system.A_exact(r)])
            product = (A**n) * product
        return max(abs(v) for v in mpmath.eig(product, left=False, right=False))


# ---------------------------------------------------------------------------------------------- the two inputs
def test_the_four_state_system_from_python_control_is_the_file_system(tmp_path):
    # every entry of FOUR at rho = 0 and 1 is a short decimal, so the shortest reprs give the same exact family
    from_ss = AffineSystem.from_statespace(_statespace(FOUR, 0), _statespace(FOUR, 1))
    from_file = load_system(_write(tmp_path, FOUR, "four.json")).system
    assert from_ss.A0 == from_file.A0 == FOUR.A0 and from_ss.A1 == from_file.A1 == FOUR.A1
    assert np.allclose(from_ss.to_statespace("0.5").A, FOUR.A(0.5), rtol=0, atol=1e-15)  # float round trip


def test_the_six_state_system_from_python_control_with_its_exact_slope(tmp_path):
    # A(1) of SIX has repeating decimals (333/1100), so its slope is given exactly as A1 (the documented pair form)
    from_ss = AffineSystem.from_statespace(_statespace(SIX, 0), [[str(x) for x in row] for row in SIX.A1])
    assert from_ss.A0 == SIX.A0 and from_ss.A1 == SIX.A1
    assert from_ss.dt == 1e-4


def test_the_same_reach_from_python_control_and_from_the_cli(tmp_path, capsys):
    from_ss = AffineSystem.from_statespace(_statespace(FOUR, 0), _statespace(FOUR, 1))
    python = interval.max_upper(from_ss, 0)
    code, out = _run(capsys, "interval", "--system", _write(tmp_path, FOUR, "f.json"), "--class", "quadratic",
                     "--no-refute")  # fmt: skip
    assert code == 0 and out["verdict"] == "certified"
    assert F(out["rho_U"]) == python.rho_hi
    # the independent bound: the golden block's own frozen end caps every certificate far below 1.7716
    assert 0.5 < python.rho_hi < FOUR_JSR_01


# ------------------------------------------------------------------------------------- the ladder on FOUR
def test_the_ladder_certifies_a_short_interval_and_verify_rechecks_it(tmp_path, capsys):
    path, cert = _write(tmp_path, FOUR, "f.json"), str(tmp_path / "q.json")
    code, out = _run(capsys, "interval", "--system", path, "--rho", "0", "0.5", "--out", cert)
    assert code == 0 and out["verdict"] == "certified" and out["class"] == "quadratic"
    assert out["system"]["n"] == 4 and out["system"]["A0"] == FOUR.to_json()["A0"]
    written = json.loads(Path(cert).read_text())
    assert "family" in written and "system" not in written
    # independent float re-check of the written P: P > 0 and P - A^T P A > 0 at both vertices (numpy eigenvalues)
    P = np.array([[float(F(x)) for x in row] for row in written["P"]])
    for rho in (0.0, 0.5):
        A = FOUR.A(rho)
        assert np.linalg.eigvalsh(P).min() > 0 and np.linalg.eigvalsh(P - A.T @ P @ A).min() > 1e-9  # margin 0.018
    code, checked = _run(capsys, "verify", cert)
    assert code == 0 and checked["valid"] is True and checked["system"]["A1"] == FOUR.to_json()["A1"]


def test_an_sos_certificate_past_the_quadratic_reach_is_written_and_rechecked(tmp_path, capsys):
    # [0, 0.66]: past the quadratic reach 0.635 from 0, below the switching witness from 0.6907
    path, cert = _write(tmp_path, FOUR, "f.json"), str(tmp_path / "s.json")
    code, out = _run(capsys, "interval", "--system", path, "--rho", "0", "0.66", "--out", cert)
    assert code == 0 and out["class"] == "sos4"
    assert [row["class"] for row in out["classes"]] == ["quadratic", "sos4"]
    written = json.loads(Path(cert).read_text())
    assert written["schema"] == "certify.polynomial/1" and "family" in written
    code, checked = _run(capsys, "verify", cert)
    assert code == 0 and checked["valid"] is True
    written["rho"] = ["0", "0.7"]  # into the refuted range: the same Gram matrices cannot hold there
    Path(cert).write_text(json.dumps(written))
    code, checked = _run(capsys, "verify", cert)
    assert code == 1 and checked["valid"] is False


def test_the_golden_pair_is_refuted_with_a_proved_witness(tmp_path, capsys):
    code, out = _run(capsys, "interval", "--system", _write(tmp_path, FOUR, "f.json"), "--rho", "0", "1",
                     "--class", "quadratic,sos4")  # fmt: skip
    assert code == 1 and out["verdict"] == "refuted" and out["certificate"] is None
    witness = out["refutation"]
    assert witness["kind"] == "switching" and "family" in witness
    assert confirm_witness_json(witness)
    radius = mp_radius(FOUR, witness["blocks"])
    assert (
        radius
        >= mpmath.mpf(F(witness["proved_radius_at_least"]).numerator) / F(witness["proved_radius_at_least"]).denominator
    )
    assert radius ** (1 / mpmath.mpf(witness["length"])) <= float(ALPHA) * PHI * (1 + 1e-12)  # never above the JSR


def test_a_toml_file_gives_the_same_decision(tmp_path, capsys):
    json_code, json_out = _run(capsys, "interval", "--system", _write(tmp_path, FOUR, "f.json"), "--rho", "0", "0.5")
    toml_code, toml_out = _run(capsys, "interval", "--system", _toml(tmp_path, FOUR, "f.toml"), "--rho", "0", "0.5")
    assert json_code == toml_code == 0
    assert json_out["certificate_sha256"] == toml_out["certificate_sha256"]


def test_the_file_rho_is_decided_when_no_flag_is_given(tmp_path, capsys):
    code, out = _run(capsys, "interval", "--system", _write(tmp_path, FOUR, "f.json", rho=["0", "0.5"]))
    assert code == 0 and out["mode"] == "decide" and out["rho_L"] == "0" and out["rho_U"] == "1/2"


def test_delta_certifies_past_the_switching_refutation_and_verify_rechecks_it(tmp_path, capsys):
    # [0, 0.9] is refuted for arbitrary switching (a witness exists from 0.69), but at |rho_(k+1) - rho_k| <= 0.01
    # every frozen A(rho) there is Schur and P(rho) may follow rho: the rate class certifies it
    path, cert = _write(tmp_path, FOUR, "f.json"), str(tmp_path / "r.json")
    code, out = _run(capsys, "interval", "--system", path, "--rho", "0", "0.9", "--class", "rate", "--delta", "0.01",
                     "--out", cert)  # fmt: skip
    assert code == 0 and out["class"] == "rate" and out["assumes"]["rate_bound"] == "1/100"
    assert "A(rho_k)" in out["assumes"]["statement"] and "(Ad)" not in out["assumes"]["statement"]
    code, checked = _run(capsys, "verify", cert)
    assert code == 0 and checked["valid"] is True
    tampered = json.loads(Path(cert).read_text())
    tampered["delta"] = "1"  # the whole interval in one step: the golden pair's switching is admissible
    (tmp_path / "t.json").write_text(json.dumps(tampered))
    code, checked = _run(capsys, "verify", str(tmp_path / "t.json"))
    assert code == 1 and checked["valid"] is False


def test_delta_past_the_frozen_end_is_refuted_by_schur_cohn(tmp_path, capsys):
    # A(1.8) of the golden block has the eigenvalue alpha (1 + sqrt(1.8 * 0.8)) = 1.43: the constant sequence
    code, out = _run(capsys, "interval", "--system", _write(tmp_path, FOUR, "f.json"), "--rho", "0", "1.8",
                     "--class", "rate", "--delta", "0.01")  # fmt: skip
    assert code == 1 and out["verdict"] == "refuted" and out["refutation"] == {"kind": "frozen", "rho": "9/5"}


def test_the_frozen_interval_is_the_golden_blocks(tmp_path, capsys):
    code, out = _run(capsys, "interval", "--system", _write(tmp_path, FOUR, "f.json"), "--rho", "0", "0.5")
    fi = out["frozen_interval"]
    (lo, hi), = fi["pieces_float"]  # fmt: skip
    assert abs(lo - FOUR_FROZEN[0]) < 1e-9 and abs(hi - FOUR_FROZEN[1]) < 1e-9  # isolated to 1e-12
    assert fi["exact"] is True and F(fi["upper"]) >= F(FOUR_FROZEN[1]) - F(1, 10**9)
    assert not frozen_schur_exact(FOUR, F(fi["upper"]))  # refuted from there: A(upper) itself is not Schur


def test_lower_on_a_family_searches_negative_rho(tmp_path, capsys):
    code, out = _run(capsys, "interval", "--system", _write(tmp_path, FOUR, "f.json"), "--rho", "-0.5", "0.5",
                     "--lower", "--no-refute")  # fmt: skip
    assert code == 0 and out["mode"] == "lower"
    # certified below 0, never past the golden block's frozen lower end (1 - q)/2 = -0.7716
    assert F(FOUR_FROZEN[0]) < F(out["rho_L"]) < 0


def test_jsr_reads_the_system_file_and_brackets_the_known_jsr(tmp_path, capsys):
    code, out = _run(capsys, "jsr", _write(tmp_path, FOUR, "f.json", rho=["0", "1"]), "--seconds", "5")
    assert code == 0
    assert F(out["lower"]) <= F(FOUR_JSR_01) * (1 + F(1, 10**12)) and FOUR_JSR_01 * (1 - 1e-12) <= F(out["upper"])
    assert F(out["lower"]) > 1  # a JSR above 1: no arbitrary-switching certificate on [0, 1] (the refutation above)


@pytest.mark.slow  # slow: a JSR enclosure from a TOML file (about 3 s); the same JSR from JSON is tested fast above
def test_jsr_of_a_toml_system_file(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text('A0 = [["1/2", "0"], ["0", "1/4"]]\nA1 = [["1/10", "0"], ["0", "0"]]\nrho = ["0", "1"]\n')
    code, out = _run(capsys, "jsr", str(path), "--seconds", "10")
    # commuting diagonal matrices: the JSR is the largest spectral radius, 0.6 at rho = 1
    assert code == 0 and F(out["lower"]) <= F(3, 5) <= F(out["upper"]) and F(out["upper"]) < F(61, 100)


# --------------------------------------------------------------------------------------- SIX and the paper
def test_six_states_reach_the_paper_blocks_end(tmp_path, capsys):
    paper = interval.max_upper(SampledSystem.paper(), "0.1")
    code, out = _run(capsys, "interval", "--system", _write(tmp_path, SIX, "s.json"), "--rho-lo", "0.1",
                     "--class", "quadratic", "--no-refute")  # fmt: skip
    assert code == 0 and F(out["rho_U"]) == paper.rho_hi  # the other blocks reach 110 and 270
    assert out["frozen_interval"]["pieces"] == [["0", "1009/10"]]  # the paper's frozen end 100.9, exactly


@pytest.mark.slow  # slow: a six-state JSR enclosure (about 2.5 s); the six-state decision and witness are fast
def test_six_states_jsr_is_the_paper_blocks(tmp_path, capsys):
    code, six = _run(capsys, "jsr", _write(tmp_path, SIX, "s.json", rho=["0.1", "60"]), "--seconds", "5")
    assert code == 0 and F(six["upper"]) < 1  # consistent with the quadratic certificate of [0.1, 60]
    paper = SampledSystem.paper().affine()
    code, alone = _run(capsys, "jsr", _write(tmp_path, paper, "p.json", rho=["0.1", "60"]), "--seconds", "5")
    # block-diagonal: JSR = max of the blocks'; the rotation's is 1/2 + 60/220 = 0.773 and the scalar's 1/2, so
    # the paper block's bounds and the six-state bounds bracket one number
    assert max(F(six["lower"]), F(alone["lower"])) <= min(F(six["upper"]), F(alone["upper"]))
    assert F(six["lower"]) > F(17, 22)  # above the rotation block's 0.7727


def test_six_states_are_refuted_by_the_paper_blocks_witness_through_the_default_ladder(tmp_path, capsys):
    code, out = _run(capsys, "interval", "--system", _write(tmp_path, SIX, "s.json"), "--rho", "0.1", "100.5")
    assert code == 1 and out["refutation"]["kind"] == "switching" and confirm_witness_json(out["refutation"])
    assert mp_radius(SIX, out["refutation"]["blocks"]) > 1
    # the witness refutes every switching class: after the quadratic one the costlier SOS rungs are skipped
    assert [row["class"] for row in out["classes"]] == ["quadratic"]


@pytest.mark.slow  # slow: the rate class on six states (about 2 s); the rate class on the four-state family is fast above
def test_six_states_delta_certifies(tmp_path, capsys):
    code, out = _run(capsys, "interval", "--system", _write(tmp_path, SIX, "s.json"), "--rho", "0.1", "60",
                     "--class", "rate", "--delta", "0.5", "--out", str(tmp_path / "r6.json"))  # fmt: skip
    assert code == 0 and out["verdict"] == "certified"
    code, checked = _run(capsys, "verify", str(tmp_path / "r6.json"))
    assert code == 0 and checked["valid"] is True


def test_the_paper_as_a_plain_A0_A1_file_gives_the_paper_reach(tmp_path, capsys):
    plain = SampledSystem.paper().affine()
    plain = AffineSystem(plain.A0, plain.A1)  # no solver hints: S = J = I, h = 1
    code, general = _run(capsys, "interval", "--system", _write(tmp_path, plain, "p.json"), "--rho-lo", "0.1",
                         "--class", "quadratic", "--no-refute")  # fmt: skip
    assert code == 0
    code, paper = _run(capsys, "interval", "--rho-lo", "0.1", "--class", "quadratic", "--no-refute")
    assert code == 0 and general["rho_U"] == paper["rho_U"]
    assert math.isclose(float(F(paper["rho_U"])), 66.4827, rel_tol=1e-6)  # README's rho_U*


def test_the_paper_commands_json_keys_are_unchanged(capsys):
    code, out = _run(capsys, "interval", "--rho", "0.1", "4", "--class", "quadratic")
    assert code == 0 and set(out["system"]) == {"k1", "k2", "Tc"}
    assert "method" not in out["frozen_interval"]  # the paper's frozen interval keeps its keys


# ------------------------------------------------------------------------------------ python-control checks
def test_dlyap_on_a_frozen_six_state_matrix_passes_the_exact_lyapunov_check():
    """control.dlyap's X for the frozen A(50) of SIX, rounded to rationals: X > 0 and X - A^T X A > 0 exactly."""
    from certify.engine.linalg import congruence, is_positive_definite, subtract

    A = SIX.A(50.0)
    X = control.dlyap(A.T, np.eye(6))  # A^T X A - X + I = 0
    Xr = tuple(tuple(F(float(x)).limit_denominator(10**15) for x in row) for row in (X + X.T) / 2)
    assert is_positive_definite(Xr)
    assert is_positive_definite(subtract(Xr, congruence(SIX.A_exact(50), Xr)))  # ~ I, exactly > 0
    # and the exact Schur-Cohn test agrees: a frozen A with a Lyapunov solution X > 0 is Schur
    from certify.engine.frozen import frozen_schur_exact

    assert frozen_schur_exact(SIX, 50)


def test_the_paper_plant_discretisation_is_control_sample_system():
    """The sampled plant (x1d), (x2d) against control.sample_system of (plant) with a zero-order hold.

    The state matrix is exactly the ZOH one (exp of the nilpotent [[0, a], [0, 0]] Tc); the disturbance enters x1
    as the ZOH's Tc; the input reaches x2 as the ZOH's Tc and x1 only one sample later (the verified timing of
    (x1d) uses x_{2,k-1}), where the ZOH has the intra-sample term a Tc^2 / 2.
    """
    from certify import derived

    a, Tc = 2.5, 1e-3
    plant = control.ss([[0.0, a], [0.0, 0.0]], [[0.0, 1.0], [1.0, 0.0]], np.eye(2), np.zeros((2, 2)))  # inputs u, d
    zoh = control.sample_system(plant, Tc, method="zoh")
    columns = {
        "x1": lambda x1, x2, u, d: derived.x1_next(x1, x2, a, d, Tc),
        "x2": lambda x1, x2, u, d: derived.x2_next(x2, u, Tc),
    }
    unit = np.eye(4)
    paper = np.array([[f(*unit[j]) for j in range(4)] for f in columns.values()])  # [A | B_u B_d] of (x1d), (x2d)
    assert np.allclose(paper[:, :2], zoh.A, rtol=0, atol=1e-15)
    assert np.allclose(paper[:, 3], zoh.B[:, 1], rtol=0, atol=1e-15)
    assert paper[1, 2] == pytest.approx(zoh.B[1, 0], abs=1e-15) and paper[0, 2] == 0
    assert zoh.B[0, 0] == pytest.approx(a * Tc**2 / 2, rel=1e-9)


def test_the_jsr_engine_takes_either_system_through_the_family_interface():
    from certify.engine.jsr.ladder import jsr_ladder
    from certify.engine.jsr.matrix_set import MatrixSet

    result = jsr_ladder(MatrixSet.of_system(FOUR, 0, 1), seconds=5)
    assert result.lower <= F(FOUR_JSR_01) * (1 + F(1, 10**12)) and F(FOUR_JSR_01) * (1 - F(1, 10**12)) <= result.upper
    paper = SampledSystem.paper()
    assert MatrixSet.of_system(paper, "0.1", "4").matrices == (paper.A_exact("0.1"), paper.A_exact(4))
