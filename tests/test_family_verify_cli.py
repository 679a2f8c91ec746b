"""`certify verify` on a certificate of an affine family (the quadratic kind's family form {A0, A1}).

Before the type checker ran on the package, the text report read k1/k2/Tc and the JSON report called
``as_dict()`` on the certificate's system, which an AffineSystem has neither of: exit 101 (internal error).
"""

import json
from fractions import Fraction as F

from general_systems import FOUR

from certify.cli.app import main
from certify.engine.certificate import family_json
from certify.engine.decide import certify_interval
from certify.verdict import Verdict


def _family_file(tmp_path):
    result = certify_interval(FOUR, F(0), F(1, 2))
    assert result.verdict is Verdict.CERTIFIED
    path = tmp_path / "family.json"
    result.certificate.dump(path)
    return path


def test_verify_reports_a_family_certificate_as_text(capsys, tmp_path):
    path = _family_file(tmp_path)
    assert main(["verify", str(path)]) == 0
    out = capsys.readouterr().out
    system_line = next(line for line in out.splitlines() if line.startswith("system"))
    assert "k1=" not in system_line and "n = 4" in system_line
    assert "VALID" in out


def test_verify_reports_a_family_certificate_as_json(capsys, tmp_path):
    path = _family_file(tmp_path)
    assert main(["verify", "--json", str(path)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["valid"] is True
    # the family's exact matrices, as the certificate file stores them (not the paper's k1, k2, Tc)
    assert out["system"] == family_json(FOUR)
    assert out["rho"] == ["0", "1/2"]
