"""certify.config: the audit TOML and the sweep grid (exact values, strict keys, one-line errors)."""

import re
from fractions import Fraction

import pytest
from _strategies import fractions
from hypothesis import given, settings

from certify.auditing.config import REPORTING_ITEMS, apply_overrides, audit_config_from_dict, load_audit_config
from certify.errors import ConfigError, ParameterError
from certify.numbers import decimal_text
from certify.sweep.config import load_sweep_config, sweep_config_from_dict
from certify.tomlfile import read_toml


def base_doc(**changes):
    doc = {"system": {"k1": "10", "k2": "100", "Tc": "1e-4"}, "certificate": {"rho": ["0.1", "4"]}}
    for dotted, value in changes.items():
        table, key = dotted.split("__")
        doc.setdefault(table, {})[key] = value
    return doc


def test_embedded_paper_config_is_the_papers_setting_exactly():
    cfg = load_audit_config()
    assert (cfg.system.k1, cfg.system.k2, cfg.system.Tc) == (10, 100, Fraction(1, 10000))
    assert cfg.rho == (Fraction(1, 10), Fraction(4))
    assert cfg.u_max == 12000
    assert cfg.observer.L == (100, 19000, 20000)
    # every reporting item of the paper's appendix except the two answered elsewhere
    answered = set(cfg.reporting_answers)
    assert answered == {k for k, _ in REPORTING_ITEMS} - {"certificate_interval"}


def test_toml_float_and_string_give_the_same_exact_value():
    a = audit_config_from_dict(base_doc(system__Tc="1e-4"))
    b = audit_config_from_dict(base_doc(system__Tc=1e-4))
    assert a.system.Tc == b.system.Tc == Fraction(1, 10000)


# (document change, words the one-line message must contain)
BAD_DOCS = [
    ({"system__Tc": "0"}, "system.Tc must be > 0"),
    ({"system__Tc": "-1e-4"}, "system.Tc must be > 0"),
    ({"system__k1": "nan"}, "system.k1"),
    ({"system__k2": float("inf")}, "system.k2"),
    ({"system__k1": True}, "system.k1 must be a number"),
    ({"system__k1": [1]}, "system.k1 must be a number"),
    ({"system__kp": "1"}, "system.kp: unknown key"),
    ({"certificate__rho": ["4", "0.1"]}, "rho_L < rho_U"),
    ({"certificate__rho": ["1", "1"]}, "rho_L < rho_U"),
    ({"certificate__rho": ["0", "4"]}, "lower end must be > 0"),
    ({"certificate__rho": ["0.1"]}, "certificate.rho"),
    ({"certificate__rho": "0.1"}, "certificate.rho must be a list"),
    ({"actuator__u_max": "0"}, "actuator.u_max must be > 0"),
    ({"observer__L": []}, "observer.L"),
    ({"observer__L": ["-5"]}, "observer.L[0] must be > 0"),
    ({"reporting__timing": 3}, "reporting.timing must be a string"),
    ({"reporting__colour": "x"}, "reporting.colour: unknown key"),
    ({"student__dataset": "d.npz"}, "student.dataset"),
    ({"residuals__nu_bar": "1"}, "residuals.eps_u_bar: missing"),
]


@pytest.mark.parametrize("change, words", BAD_DOCS)
def test_bad_config_names_the_key_on_one_line(change, words):
    with pytest.raises(ConfigError) as info:
        audit_config_from_dict(base_doc(**change), "x.toml")  # the source name prefixes the message
    message = str(info.value)
    assert words in message and "\n" not in message and message.startswith("x.toml: ")


def test_unknown_table_and_missing_keys():
    doc = base_doc()
    doc["extra"] = {"a": 1}
    with pytest.raises(ConfigError, match="extra: unknown table"):
        audit_config_from_dict(doc)
    doc = base_doc()
    del doc["system"]["Tc"]
    with pytest.raises(ConfigError, match="system.Tc: missing"):
        audit_config_from_dict(doc)
    with pytest.raises(ConfigError, match="system must be a table"):
        audit_config_from_dict({"system": 3, "certificate": {"rho": ["1", "2"]}})


def test_malformed_toml_and_missing_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[system\nk1 = ")
    with pytest.raises(ConfigError, match="malformed TOML"):
        read_toml(bad)
    with pytest.raises(ConfigError, match="no such file"):
        load_audit_config(tmp_path / "absent.toml")


def test_flags_override_the_file_and_are_named_in_errors():
    cfg = load_audit_config()
    new = apply_overrides(cfg, Tc="1e-6", rho=("0.5", "2"))
    assert new.system.Tc == Fraction(1, 10**6) and new.system.k1 == cfg.system.k1
    assert new.rho == (Fraction(1, 2), Fraction(2))
    assert "--Tc" in new.describe()
    assert apply_overrides(cfg) is cfg
    for kwargs, words in (
        ({"Tc": "0"}, "--Tc must be > 0"),
        ({"k1": "abc"}, "--k1"),
        ({"rho": ("3", "2")}, "--rho must satisfy LO < HI"),
        ({"rho": ("-1", "2")}, "--rho LO must be > 0"),
        ({"k2": "inf"}, "--k2"),
    ):
        with pytest.raises(ParameterError, match=words):
            apply_overrides(cfg, **kwargs)


def test_as_dict_round_trips():
    cfg = load_audit_config()
    again = audit_config_from_dict(cfg.as_dict(), cfg.source)
    assert again.system.as_dict() == cfg.system.as_dict()
    assert (again.rho, again.observer, again.reporting, again.title) == (
        cfg.rho,
        cfg.observer,
        cfg.reporting,
        cfg.title,
    )


@settings(max_examples=200, deadline=None)
@given(fractions(min_value=-(10**6), max_value=10**6, max_denominator=10**8))
def test_decimal_text_is_exact(x):
    assert Fraction(decimal_text(x)) == x


def test_sweep_example_is_a_10_by_10_grid_over_k2_and_Tc():
    cfg = load_sweep_config(
        str(__import__("importlib.resources").resources.files("certify.audits") / "sweep-example.toml")
    )
    assert cfg.varying == ("k2", "Tc") and len(cfg) == 100
    values = cfg.values
    assert values["k2"][0] < values["k2"][-1] and len(set(values["Tc"])) == 10


def test_sweep_grid_spacing_and_errors():
    doc = {
        "system": {"k1": "10"},
        "certificate": {"rho_L": "0.1"},
        "grid": {"k2": {"start": "10", "stop": "1000", "num": 3}, "Tc": ["1e-4", "1e-5"]},
    }
    cfg = sweep_config_from_dict(doc)
    assert cfg.values["k2"] == (10, 100, 1000)  # log spacing; 100 is exact after 4-digit rounding
    assert len(cfg.points()) == 6 and {p["Tc"] for p in cfg.points()} == {Fraction(1, 10**4), Fraction(1, 10**5)}
    bad = [
        ({"grid": {"k2": {"start": "10", "stop": "1000"}}}, "grid.k2.num: missing"),
        ({"grid": {"k2": {"start": "10", "stop": "1", "num": 0}}}, "grid.k2.num must be a positive integer"),
        ({"grid": {"k2": {"start": "10", "stop": "100", "num": 2, "spacing": "cubic"}}}, "spacing"),
        ({"grid": {"k2": ["1", "1"]}}, "repeated"),
        ({"grid": {"k2": ["0"]}}, "grid.k2[0] must be > 0"),
        ({"grid": {"Tc": ["1e-4"], "k9": ["1"]}}, "grid.k9: unknown key"),
        ({"grid": {}}, "grid: missing or empty"),
    ]
    for change, words in bad:
        d = {"system": {"k1": "10", "k2": "100", "Tc": "1e-4"}, "certificate": {"rho_L": "0.1"}}
        d.update(change)
        if "k2" in change.get("grid", {}):
            del d["system"]["k2"]
        with pytest.raises(ConfigError, match=re.escape(words)):
            sweep_config_from_dict(d)
    with pytest.raises(ConfigError, match="both as a base value"):
        sweep_config_from_dict(
            {"system": {"k1": "10", "k2": "100", "Tc": "1e-4"}, "certificate": {"rho_L": "0.1"}, "grid": {"k2": ["5"]}}
        )


def test_student_paths_are_relative_to_the_config_file(tmp_path):
    cfg_file = tmp_path / "sub" / "a.toml"
    cfg_file.parent.mkdir()
    cfg_file.write_text(
        '[system]\nk1 = "10"\nk2 = "100"\nTc = "1e-4"\n[certificate]\nrho = ["0.1", "4"]\n'
        f'[student]\nmodel = "m"\ndataset = "{tmp_path / "d.npz"}"\n'
    )
    with pytest.raises(ConfigError, match=r"student.model m: no such file"):  # checked at load, named as written
        load_audit_config(cfg_file)
    (cfg_file.parent / "m").mkdir()
    (tmp_path / "d.npz").write_bytes(b"")
    cfg = load_audit_config(cfg_file)
    assert cfg.student.model == str(cfg_file.parent / "m")
    assert cfg.student.dataset == str(tmp_path / "d.npz")  # absolute paths stay as given


def test_bare_toml_floats_are_read_exactly_from_their_text(tmp_path):
    from fractions import Fraction

    from certify.auditing.config import load_audit_config

    path = tmp_path / "a.toml"
    # 0.00010000000000000000001 is the same binary float as 0.0001: read exactly it must differ
    path.write_text("[system]\nk1 = 10\nk2 = 100\nTc = 0.00010000000000000000001\n[certificate]\nrho = [0.1, 4]\n")
    cfg = load_audit_config(path)
    assert cfg.system.Tc == Fraction("0.00010000000000000000001") != Fraction(1, 10000)
    assert cfg.rho[0] == Fraction(1, 10)


@pytest.mark.parametrize(
    "text",
    ["k1 = " + "[" * 5000 + "]" * 5000, "x = " + "{a = " * 3000 + "1" + "}" * 3000],
    ids=["nested-arrays", "nested-inline-tables"],
)
def test_a_deeply_nested_toml_is_one_config_error(tmp_path, text):
    # tomllib parses nesting recursively: a RecursionError was an internal error (exit 101)
    path = tmp_path / "deep.toml"
    path.write_text("[system]\n" + text + "\n")
    with pytest.raises(ConfigError, match="nested too deeply"):
        load_audit_config(path)
    with pytest.raises(ConfigError, match="nested too deeply"):
        load_sweep_config(path)


@pytest.mark.parametrize("value", ["\uff11\uff10", "\u0661\u0660", "1_0", "\u00a010", "\u0968"])
def test_config_values_take_ascii_digits_only(value):
    doc = {"system": {"k1": value, "k2": "100", "Tc": "1e-4"}, "certificate": {"rho": ["0.1", "4"]}}
    with pytest.raises(ConfigError, match="system.k1"):
        audit_config_from_dict(doc, "a.toml")
    grid = {"system": {"k1": "10"}, "certificate": {"rho_L": "0.1"}, "grid": {"k2": [value], "Tc": ["1e-4"]}}
    with pytest.raises(ConfigError, match=r"grid.k2\[0\]"):
        sweep_config_from_dict(grid, "g.toml")
