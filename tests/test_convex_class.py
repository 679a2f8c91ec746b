"""The convex classes of ``certify interval --class convex4/6/8``: named, not in the default ladder, verdicts from the
exact check of certify.convex/1, the certificate written by --out and re-checked by certify verify."""

from __future__ import annotations

import contextlib
import io
import json
from fractions import Fraction as F

import pytest

from certify.cli.app import main
from certify.engine import classes, kinds
from certify.engine.system import SampledSystem


def _interval(*argv: str) -> tuple[int, dict]:
    stdout = io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(io.StringIO()):
        code = main(["interval", *argv, "--json"])
    return code, json.loads(stdout.getvalue())


def test_the_convex_classes_are_named_and_the_default_ladder_is_unchanged():
    assert [c.name for c in classes.select(None)] == ["quadratic", "sos4", "sos6", "sos8"]
    assert [c.name for c in classes.select("convex4,convex6,convex8")] == ["convex4", "convex6", "convex8"]
    assert set(classes.CLASSES) >= {"convex4", "convex6", "convex8"}


def test_convex4_decides_an_interval_beyond_the_quadratic_reach_from_rho_L_005(tmp_path):
    """From rho_L = 0.05 the quadratic class stops at 0.563 and convex4 at 3.52 (docs/convex.md): [0.05, 3.5] is
    certified by convex4 with a certify.convex/1 file that certify verify re-checks."""
    out = tmp_path / "c.json"
    code, doc = _interval("--class", "convex4", "--rho", "0.05", "3.5", "--no-refute", "--out", str(out))
    assert code == 0 and doc["verdict"] == "certified" and doc["class"] == "convex4"
    assert doc["certificate"]["schema"] == "certify.convex/1" and doc["certificate"]["degree"] == 4
    kind, cert = kinds.read(out)
    assert kind.check(cert).valid is True and cert.rho == (F(1, 20), F(7, 2))
    assert main(["verify", str(out)]) == 0
    result = classes.CLASSES["convex4"].decide(SampledSystem.paper(), F(1, 20), F(7, 2))
    assert classes.class_of(result) == "convex4"


def test_convex4_is_inconclusive_past_its_reach():
    """Past its measured reach (3.52013 from 0.05) convex4 proves nothing: the ladder must not say certified."""
    code, doc = _interval("--class", "convex4", "--rho", "0.05", "3.6", "--no-refute")
    assert code == 3 and doc["verdict"] == "inconclusive" and doc["certificate"] is None


@pytest.mark.slow  # slow: a bisection of degree-4 convex-norm solves (about 4 s); the class's decision and its exact check are tested fast above
def test_the_convex4_search_reports_its_reach_with_an_exactly_checked_certificate():
    """The bisection of the convex class (max_interval) as a row of certify interval: between the two decisions
    above, and the certificate of the reached end re-checked exactly."""
    code, doc = _interval("--class", "convex4", "--rho-lo", "0.05", "--no-refute")
    assert code == 0 and doc["class"] == "convex4" and [row["class"] for row in doc["classes"]] == ["convex4"]
    reached = F(doc["rho_U"])
    assert F(7, 2) <= reached < F(18, 5)
    cert = kinds.KINDS["certify.convex/1"].from_json(doc["certificate"])
    assert kinds.check(cert).valid is True and cert.rho == (F(1, 20), reached)
