"""The ``rate`` class of ``certify interval`` (--delta D): its own statement, its own refuted-from end."""

from __future__ import annotations

import json
from fractions import Fraction

import pytest

from certify.cli.app import main
from certify.engine import kinds
from certify.engine.classes import RATE, select
from certify.engine.rate.certificate import from_decoded
from certify.engine.rate.interval import max_upper_rate
from certify.engine.rate.search import frozen_limit
from certify.engine.system import SampledSystem
from certify.errors import ExitCode, ParameterError

PAPER = SampledSystem("10", "100", "1/10000")


def run_json(argv, capsys):
    code = main(["interval", *argv, "--json"])
    return code, json.loads(capsys.readouterr().out)


@pytest.fixture(scope="module")
def paper_rate_search():
    return max_upper_rate(PAPER, "0.1", "0.12")


def test_rate_class_reaches_almost_the_frozen_limit(paper_rate_search):
    """Under the deployed loop's rate (0.12 per sample, docs/rate.md) [0.1, rho_U] is certified to within
    0.1% of the frozen limit 100.9, where no certificate of any kind can exist."""
    search = paper_rate_search
    assert search.certified and search.verification.valid
    limit = frozen_limit(PAPER)
    assert limit == Fraction(1009, 10)
    assert Fraction(1008, 10) <= search.rho_hi < limit
    assert search.bracket[0] == search.rho_hi and search.bracket[1] <= limit
    # the certificate is of exactly [0.1, rho_U] at delta = 0.12, and re-checks from its JSON
    cert = search.certificate
    assert cert.rho == (Fraction(1, 10), search.rho_hi) and cert.delta == Fraction(3, 25)
    assert kinds.check(from_decoded(json.loads(json.dumps(cert.to_json())))).valid


def test_rate_class_needs_delta_and_names_the_flag():
    with pytest.raises(ParameterError, match="--delta"):
        select("rate")
    assert [c.name for c in select(None, Fraction(1, 10))][-1] == RATE
    assert RATE not in [c.name for c in select(None)]


def test_rate_class_without_delta_is_bad_input(capsys):
    assert main(["interval", "--class", "rate"]) == ExitCode.BAD_INPUT
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--delta" in err


@pytest.mark.parametrize("bad", ["-1", "abc", "1e400"])
def test_bad_delta_is_bad_input(bad, capsys):
    assert main(["interval", "--class", "rate", "--delta", bad]) == ExitCode.BAD_INPUT
    assert "--delta" in capsys.readouterr().err


def test_past_the_frozen_limit_the_rate_class_is_refuted(capsys):
    code, out = run_json(["--rho", "0.1", "101", "--class", "rate", "--delta", "0.12"], capsys)
    assert code == ExitCode.REFUTED and out["verdict"] == "refuted"
    assert out["refutation"]["kind"] == "frozen" and out["assumes"]["rate_bound"] == "3/25"


def test_decide_under_a_rate_bound_certifies_what_no_switching_class_can(capsys):
    """[0.1, 100.8] is refuted for arbitrary switching (witness from 100.46) but certified at delta = 0.12."""
    code, out = run_json(["--rho", "0.1", "100.8", "--class", "rate", "--delta", "0.12"], capsys)
    assert code == ExitCode.CERTIFIED and out["class"] == RATE
    assert out["certificate"]["schema"] == "certify.rate/1" and out["verification"]["valid"] is True
    assert "per sample" in out["assumes"]["statement"]


def test_rate_row_is_refuted_only_from_the_frozen_limit(capsys):
    code, out = run_json(["--class", "quadratic,rate", "--delta", "0.12", "--no-refute"], capsys)
    assert code == ExitCode.CERTIFIED
    rows = {row["class"]: row for row in out["classes"]}
    assert out["class"] == "quadratic"  # the headline answer stays the arbitrary-switching one
    assert rows[RATE]["refuted_from"] == "1009/10" and rows[RATE]["assumes"]["rate_bound"] == "3/25"
    assert Fraction(rows[RATE]["certified_up_to"]) > Fraction(rows["quadratic"]["certified_up_to"])


def test_the_assumes_line_says_the_rate_class_proves_Ad_for_a_constant_plant_gain(capsys):
    """The 0.12 per sample comes from a varying a, but (augrec)/(Ad) hold for a constant a: the output says so."""
    code, out = run_json(["--rho", "0.1", "100.8", "--class", "rate", "--delta", "0.12"], capsys)
    assert code == ExitCode.CERTIFIED
    statement = out["assumes"]["statement"]
    assert "A_d(rho_k)" in statement and "constant plant gain a" in statement and "(jumpdir)" in statement


def test_the_audit_rate_item_and_its_json_state_the_constant_gain_caveat(paper_audit):
    from certify.engine.rate.deployed import CONSTANT_GAIN_CAVEAT

    result = paper_audit  # certify.audit() of the paper's config (tests/conftest.py)
    detail = result.item("rate").detail
    assert detail.endswith(CONSTANT_GAIN_CAVEAT) and "a changing a adds the (jumpdir) term" in detail
    assert "holds while a is constant" in CONSTANT_GAIN_CAVEAT


def _paragraphs(text: str) -> list[str]:
    return [p for p in text.split("\n\n") if p.strip()]


def test_every_doc_paragraph_showing_the_deployed_rate_states_the_caveat():
    """Wherever README or docs show the rate of the deployed loop (0.12 per sample), the same paragraph (or table
    row) says that (Ad) holds for a constant a and that the (jumpdir) term of a changing a is not covered."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    shown = 0
    for path in [root / "README.md", *sorted((root / "docs").glob("*.md"))]:
        for block in _paragraphs(path.read_text(encoding="utf-8")):
            units = block.splitlines() if block.lstrip().startswith("|") else [block]
            for unit in units:
                if "0.12 per sample" in unit or "delta = 0.12" in unit:
                    shown += 1
                    assert "constant" in unit and "jumpdir" in unit, f"{path.name}: {unit[:200]}"
    assert shown >= 4  # README (table and text), docs/rate.md, docs/certificate.md
