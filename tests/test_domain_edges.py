"""Domain edges are settled before the work or by capping the search at the supported range, never by an error after
the progress lines (issue 22): what can be checked up front is (a config's rho, the rho box of a_range x clip), and a
derived end past [1e-9, 1e9] (a frozen limit of 9.99e9, a witness search below 1e-9) caps the search there, with a
note in the output.  A known gain (a_min = a_max) runs as documented.
"""

from __future__ import annotations

import contextlib
import io
import json
import re
from fractions import Fraction as F

import pytest

from certify.auditing.config import AuditConfig, audit_config_from_dict
from certify.cli.app import main
from certify.deployed_loop import deployed_loop
from certify.engine.region import certificate as region_file
from certify.engine.region.clip import KNOWN_GAIN_MARGIN, tightest_margin
from certify.engine.region.domain import Domain
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError, ConfigError, ExitCode, ParameterError


def _interval(*argv: str) -> tuple[int, dict, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["interval", *argv, "--json"])
    return code, json.loads(out.getvalue()), err.getvalue()


@pytest.mark.parametrize(
    "argv",
    [
        ["--k2", "1e-6"],  # frozen limit 9.99e9 > 1e9
        # slow: each runs its search to the 4-s budget; the first case shows the same cap in the fast tier
        pytest.param(["--k1", "1e-9", "--k2", "1e-9", "--Tc", "1e-6"], marks=pytest.mark.slow),  # frozen limit 1e15
        pytest.param(["--class", "sos4", "--k2", "1e-6"], marks=pytest.mark.slow),
        pytest.param(["--lower", "--rho-hi", "1e-7"], marks=pytest.mark.slow),  # rho_L* / 100 < 1e-9
    ],
    ids=["k2-1e-6", "tiny-gains", "sos4-k2-1e-6", "lower-1e-7"],
)
def test_a_derived_end_past_the_supported_range_caps_the_search_instead_of_failing_after_the_work(argv):
    code, doc, err = _interval(*argv, "--budget", "4")
    assert code in (ExitCode.CERTIFIED, ExitCode.REFUTED, ExitCode.INCONCLUSIVE), err
    assert "outside the supported range" not in err and "error" not in doc
    if doc.get("refutation") is None:  # no witness inside the range: the output says where the search stopped
        assert "end of the supported range" in doc["domain_note"]


@pytest.mark.slow  # slow: the capped search of the JSON rows above, read from the text output (about 3 s)
def test_the_capped_search_says_so_in_text(capsys):
    assert main(["interval", "--k1", "1e-9", "--k2", "1e-9", "--Tc", "1e-6", "--budget", "3"]) in (0, 1, 3)
    out = capsys.readouterr().out
    assert "domain           the switching search stops at rho = 1e9, the end of the supported range" in out


def _config(**tables) -> dict:
    doc = {"system": {"k1": "10", "k2": "100", "Tc": "1e-4"}, "certificate": {"rho": ["0.1", "4"]}}
    doc.update(tables)
    return doc


@pytest.mark.parametrize(
    "rho, where", [(["0.1", "1e300"], "certificate.rho[1]"), (["1e-12", "4"], "certificate.rho[0]")]
)
def test_a_config_rho_is_checked_against_the_domain_when_loaded(rho, where):
    with pytest.raises(ConfigError, match=re.escape(where) + " = .* is outside the supported range"):
        audit_config_from_dict(_config(certificate={"rho": rho}), "a.toml")
    with pytest.raises(ConfigError, match="outside the supported range"):  # the API validates the same way
        AuditConfig(system={"k1": "10", "k2": "100", "Tc": "1e-4"}, rho=tuple(rho))


def test_a_rho_box_past_the_domain_is_refused_up_front_everywhere():
    plant = {"a_range": ["1e8", "1e9"], "d_range": ["0", "8"]}
    with pytest.raises(ConfigError, match=r"plant.a_range x student.clip: the rho box .* = \[50000000, 12000000000\]"):
        audit_config_from_dict(_config(plant=plant, student={"clip": ["0.5", "12"]}), "a.toml")
    with pytest.raises(ParameterError, match="rho box"):
        Domain.of(("1e8", "1e9"), ("0", "8"), ("0.5", "12"), "12000")
    cert = region_file.from_json  # a region certificate file over such a domain is malformed, not a crash
    with pytest.raises(CertificateFormatError, match="domain: .*rho box"):
        cert(
            {
                "schema": "certify.region/1",
                "system": {"k1": "10", "k2": "100", "Tc": "1/10000"},
                "domain": {"a_range": ["1e8", "1e9"], "d_range": ["0", "8"], "clip": ["1/2", "12"], "u_max": "12000"},
                "rho_box": ["0", "1"],
                "P": [["1", "0", "0"], ["0", "1", "0"], ["0", "0", "1"]],
                "level": "1",
                "directions": {"reference_step": [], "regime_jump": [], "action_jump": []},
                "gamma_squared": "1/2",
                "claims": {},
                "sha256": "0" * 64,
            }
        )


def test_region_refuses_the_box_before_any_work(capsys):
    assert main(["region", "--a", "1e8", "1e9", "--fast"]) == ExitCode.BAD_INPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "certify region: error: --a x student.clip: the rho box [a_min alpha_L, a_max alpha_U] = "
        "[50000000, 12000000000] is outside the supported range [1e-9, 1e9]"
    ]


def test_a_known_gain_runs_as_documented():
    """a_min = a_max (a known gain): the tight clip (1/a, 1/a) is a point, so the clip search starts just above it."""
    a = (F(1, 2), F(1, 2))
    assert tightest_margin(a) == KNOWN_GAIN_MARGIN > 1 and tightest_margin((F(1, 10), F(9, 10))) == 1
    result = deployed_loop(
        SampledSystem.paper(), a, ("0", "8"), "12000", ("0.5", "12"), scenarios=False, falsify=False, tradeoff_points=0
    )
    assert result.recommended.clip is not None
    c0, c1 = result.recommended.clip
    assert c0 < 2 < c1 and result.box.certified and result.certificate is not None
    assert result.domain.a_range == a and result.dwell is not None and result.dwell.samples is not None


def test_a_known_gain_config_runs_through_certify_region(tmp_path, capsys):
    text = (
        '[system]\nk1 = "10"\nk2 = "100"\nTc = "1e-4"\n[certificate]\nrho = ["0.1", "4"]\n[actuator]\nu_max = "12000"\n'
        '[plant]\na_range = ["0.5", "0.5"]\nd_range = ["0", "8"]\n[student]\nclip = ["0.5", "12"]\n'
    )
    path = tmp_path / "known.toml"
    path.write_text(text, encoding="utf-8")
    code = main(["region", str(path), "--fast", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == ExitCode.CERTIFIED and out["verdict"] == "certified"
