"""The audit configuration (``audits/*.toml``) and the sweep grid, parsed into
frozen, validated dataclasses.

Every number that reaches a certificate (k1, k2, Tc, rho) is held as an exact
``Fraction`` parsed from its decimal text ("1e-4" is 1/10000).  TOML floats are
read through their shortest repr, so ``Tc = 1e-4`` and ``Tc = "1e-4"`` give the
same exact value; strings are preferred and used throughout ``audits/``.

Validation is strict: an unknown table or key, a wrong type, a non-finite or
non-positive value, or a reversed interval raises :class:`ConfigError` whose
one-line message names the key (``system.Tc``) or the flag (``--Tc``).  The
format, with every key, unit and default, is documented in ``audits/README.md``.
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field, replace
from fractions import Fraction
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

from certify.errors import ConfigError, ParameterError
from certify.numbers import format_exact, parse_exact
from certify.system import SampledSystem

#: The paper's "Recommended reporting checklist" (appendix), in its order.
#: ``certificate_interval`` is answered from ``[certificate] rho`` and
#: ``empirical_fraction`` from a measured coverage when one is available;
#: every other item is answered by the ``[reporting]`` table or marked missing.
REPORTING_ITEMS: tuple[tuple[str, str], ...] = (
    ("information_set", "exact student information set"),
    ("timing", "timing and delay conventions"),
    ("regime_ranges", "regime ranges and switching/rate limits"),
    ("conflict_diagnostics", "conflict diagnostics"),
    ("splits", "trajectory-level splits"),
    ("label_threshold", "latent-label conditioning threshold"),
    ("saturation_noise", "saturation and noise rules"),
    ("observer_tuning", "observer tuning protocol"),
    ("certificate_interval", "certificate interval"),
    ("empirical_fraction", "empirical fraction inside that interval"),
    ("failures", "every failure"),
)
_REPORTING_KEYS = tuple(key for key, _ in REPORTING_ITEMS if key != "certificate_interval")

#: The a values of the paper's observer scan (Section 7), the default a grid of the map.
PAPER_OBSERVER_A: tuple[str, ...] = ("0.1", "0.2", "0.4", "0.5", "0.6", "0.8", "1", "1.2", "1.5", "2")


# --------------------------------------------------------------------------- helpers
def decimal_text(x: Fraction) -> str:
    """A readable exact name: the finite decimal when there is one ("0.0001"), else "p/q"."""
    den = x.denominator
    twos = fives = 0
    while den % 2 == 0:
        den //= 2
        twos += 1
    while den % 5 == 0:
        den //= 5
        fives += 1
    if den != 1:
        return format_exact(x)
    digits = max(twos, fives)
    if digits == 0:
        return str(x.numerator)
    scaled = abs(x.numerator) * (10**digits // x.denominator)
    text = str(scaled).rjust(digits + 1, "0")
    sign = "-" if x < 0 else ""
    return f"{sign}{text[:-digits]}.{text[-digits:]}"


class TomlDecimal(str):
    """A bare TOML float kept as its decimal text, so ``Tc = 0.0001`` is read exactly
    (1/10000), never through the binary float; ``inf``/``nan`` fail in ``parse_exact``."""


def _where(source: str | None, key: str) -> str:
    return f"{source}: {key}" if source else key


def _number(raw: Any, key: str, source: str | None) -> Fraction:
    """An exact number from a TOML string, integer or float; errors name ``key``."""
    if isinstance(raw, (dict, list)):
        raise ConfigError(f"{_where(source, key)} must be a number (a string such as \"1e-4\"), got a {'table' if isinstance(raw, dict) else 'list'}")
    if not isinstance(raw, (str, int, float)) or isinstance(raw, bool):
        raise ConfigError(f"{_where(source, key)} must be a number (a string such as \"1e-4\"), got {type(raw).__name__} {raw!r}")
    if isinstance(raw, TomlDecimal) and raw.lstrip("+-") in ("inf", "nan"):
        raise ConfigError(f"{_where(source, key)} must be finite, got {raw}")
    try:
        return parse_exact(raw, key)
    except ParameterError as exc:
        raise ConfigError(f"{source}: {exc}" if source else str(exc)) from None


def _positive(raw: Any, key: str, source: str | None) -> Fraction:
    x = _number(raw, key, source)
    if x <= 0:
        raise ConfigError(f"{_where(source, key)} must be > 0, got {format_exact(x)}")
    return x


def _text(raw: Any, key: str, source: str | None) -> str:
    if not isinstance(raw, str) or isinstance(raw, TomlDecimal):
        raise ConfigError(f"{_where(source, key)} must be a string, got {type(raw).__name__} {raw!r}")
    if not raw.strip():
        raise ConfigError(f"{_where(source, key)} must not be empty")
    return raw.strip()


def _list(raw: Any, key: str, source: str | None, min_len: int = 1) -> list:
    if not isinstance(raw, list):
        raise ConfigError(f"{_where(source, key)} must be a list, got {type(raw).__name__} {raw!r}")
    if len(raw) < min_len:
        raise ConfigError(f"{_where(source, key)} must hold at least {min_len} value(s), got {len(raw)}")
    return raw


def _table(doc: Mapping[str, Any], name: str, allowed: tuple[str, ...], source: str | None) -> dict[str, Any]:
    raw = doc.get(name, {})
    if not isinstance(raw, dict):
        raise ConfigError(f"{_where(source, name)} must be a table ([{name}]), got {type(raw).__name__}")
    for key in raw:
        if key not in allowed:
            raise ConfigError(f"{_where(source, f'{name}.{key}')}: unknown key (allowed in [{name}]: {', '.join(allowed)})")
    return raw


def _check_tables(doc: Mapping[str, Any], allowed: tuple[str, ...], source: str | None) -> None:
    for key in doc:
        if key not in allowed:
            raise ConfigError(f"{_where(source, key)}: unknown table or key (allowed: {', '.join(allowed)})")


def _rho_interval(lo: Fraction, hi: Fraction, where: str) -> tuple[Fraction, Fraction]:
    if lo <= 0:
        raise ConfigError(f"{where} lower end must be > 0, got {format_exact(lo)}")
    if hi <= lo:
        raise ConfigError(f"{where} must satisfy rho_L < rho_U, got [{format_exact(lo)}, {format_exact(hi)}]")
    return lo, hi


def read_toml(path: str | Path | None, default: str = "paper.toml") -> tuple[dict[str, Any], str]:
    """Parse a TOML file (or the embedded ``certify.audits/<default>``); returns (document, source name)."""
    if path is None:
        text = resources.files("certify.audits").joinpath(default).read_text(encoding="utf-8")
        source = f"audits/{default}"
    else:
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise ConfigError(f"config {path}: no such file") from None
        except IsADirectoryError:
            raise ConfigError(f"config {path}: is a directory, expected a TOML file") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise ConfigError(f"config {path}: cannot be read ({exc})") from None
        source = str(path)
    try:
        return tomllib.loads(text, parse_float=TomlDecimal), source
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{source}: malformed TOML: {exc}") from None


# --------------------------------------------------------------------------- audit config
@dataclass(frozen=True)
class ObserverConfig:
    """The nominal DOB of (dobcontrol)-(dob): gains L [1/s] to check and the a grid of the map."""

    L: tuple[Fraction, ...]
    a: tuple[Fraction, ...]

    def __post_init__(self) -> None:
        if not self.L or any(x <= 0 for x in self.L):
            raise ConfigError("observer.L must be a non-empty list of positive gains")
        if not self.a or any(x <= 0 for x in self.a):
            raise ConfigError("observer.a must be a non-empty list of positive plant gains")


@dataclass(frozen=True)
class ResidualBounds:
    """Bounds for the ultimate bound of (iss) through (g): |nu| <= nu_bar [1/s units of delta x1],
    |eps_u| <= eps_u_bar [units of u], a <= a_max [-]."""

    nu_bar: Fraction
    eps_u_bar: Fraction
    a_max: Fraction

    def __post_init__(self) -> None:
        for name in ("nu_bar", "eps_u_bar"):
            if getattr(self, name) < 0:
                raise ConfigError(f"residuals.{name} must be >= 0")
        if self.a_max <= 0:
            raise ConfigError("residuals.a_max must be > 0")


@dataclass(frozen=True)
class StudentConfig:
    """A trained student folder and (optionally) a dataset for the empirical rho coverage."""

    model: str | None = None
    dataset: str | None = None


@dataclass(frozen=True)
class AuditConfig:
    """One audit: the system, the claimed rho interval, and what the report must answer."""

    system: SampledSystem
    rho: tuple[Fraction, Fraction]
    u_max: Fraction | None = None
    observer: ObserverConfig | None = None
    residuals: ResidualBounds | None = None
    student: StudentConfig = field(default_factory=StudentConfig)
    reporting: tuple[tuple[str, str], ...] = ()
    supplied_P: str | None = None
    title: str = "audit"
    source: str = "<flags>"
    overrides: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.system, SampledSystem):
            raise ConfigError("system must be a SampledSystem")
        _rho_interval(self.rho[0], self.rho[1], "certificate.rho")
        if self.u_max is not None and self.u_max <= 0:
            raise ConfigError("actuator.u_max must be > 0")
        unknown = [k for k, _ in self.reporting if k not in _REPORTING_KEYS]
        if unknown:
            raise ConfigError(f"reporting.{unknown[0]}: unknown key")

    @property
    def reporting_answers(self) -> dict[str, str]:
        return dict(self.reporting)

    def as_dict(self) -> dict[str, Any]:
        """Exact strings, for reports and the JSON output (round-trips through :func:`audit_config_from_dict`)."""
        out: dict[str, Any] = {
            "title": self.title,
            "system": self.system.as_dict(),
            "certificate": {"rho": [format_exact(self.rho[0]), format_exact(self.rho[1])]},
        }
        if self.supplied_P is not None:
            out["certificate"]["P"] = self.supplied_P
        if self.u_max is not None:
            out["actuator"] = {"u_max": format_exact(self.u_max)}
        if self.observer is not None:
            out["observer"] = {"L": [format_exact(x) for x in self.observer.L], "a": [format_exact(x) for x in self.observer.a]}
        if self.residuals is not None:
            out["residuals"] = {k: format_exact(getattr(self.residuals, k)) for k in ("nu_bar", "eps_u_bar", "a_max")}
        student = {k: v for k, v in (("model", self.student.model), ("dataset", self.student.dataset)) if v is not None}
        if student:
            out["student"] = student
        if self.reporting:
            out["reporting"] = dict(self.reporting)
        return out

    def describe(self) -> str:
        """One line naming the config, for figure captions and report headers."""
        s = self.system
        extra = f" (overridden: {', '.join(self.overrides)})" if self.overrides else ""
        d = decimal_text
        return (
            f"{self.source}{extra}: k1={d(s.k1)} 1/s, k2={d(s.k2)} 1/s, "
            f"Tc={d(s.Tc)} s, rho in [{d(self.rho[0])}, {d(self.rho[1])}]"
        )


_AUDIT_TABLES = ("title", "system", "certificate", "actuator", "observer", "residuals", "student", "reporting")


def audit_config_from_dict(doc: Mapping[str, Any], source: str | None = None) -> AuditConfig:
    """Validate a parsed TOML document; see ``audits/README.md`` for the keys."""
    _check_tables(doc, _AUDIT_TABLES, source)
    title = _text(doc["title"], "title", source) if "title" in doc else (Path(source).stem if source else "audit")

    sys_t = _table(doc, "system", ("k1", "k2", "Tc"), source)
    for key in ("k1", "k2", "Tc"):
        if key not in sys_t:
            raise ConfigError(f"{_where(source, f'system.{key}')}: missing (required)")
    k1 = _positive(sys_t["k1"], "system.k1", source)
    k2 = _positive(sys_t["k2"], "system.k2", source)
    Tc = _positive(sys_t["Tc"], "system.Tc", source)

    cert_t = _table(doc, "certificate", ("rho", "P"), source)
    supplied_P = _text(cert_t["P"], "certificate.P", source) if "P" in cert_t else None
    if "rho" not in cert_t:
        raise ConfigError(f"{_where(source, 'certificate.rho')}: missing (required, e.g. rho = [\"0.1\", \"4\"])")
    rho_raw = _list(cert_t["rho"], "certificate.rho", source, 2)
    if len(rho_raw) != 2:
        raise ConfigError(f"{_where(source, 'certificate.rho')} must be [rho_L, rho_U], got {len(rho_raw)} values")
    rho = _rho_interval(
        _number(rho_raw[0], "certificate.rho[0]", source),
        _number(rho_raw[1], "certificate.rho[1]", source),
        _where(source, "certificate.rho"),
    )

    act_t = _table(doc, "actuator", ("u_max",), source)
    u_max = _positive(act_t["u_max"], "actuator.u_max", source) if "u_max" in act_t else None

    observer = None
    if "observer" in doc:
        obs_t = _table(doc, "observer", ("L", "a"), source)
        if "L" not in obs_t:
            raise ConfigError(f"{_where(source, 'observer.L')}: missing (required when [observer] is given)")
        L = tuple(_positive(x, f"observer.L[{i}]", source) for i, x in enumerate(_list(obs_t["L"], "observer.L", source)))
        a_raw = obs_t.get("a", list(PAPER_OBSERVER_A))
        a = tuple(_positive(x, f"observer.a[{i}]", source) for i, x in enumerate(_list(a_raw, "observer.a", source)))
        observer = ObserverConfig(L=L, a=a)

    residuals = None
    if "residuals" in doc:
        res_t = _table(doc, "residuals", ("nu_bar", "eps_u_bar", "a_max"), source)
        vals = {}
        for key in ("nu_bar", "eps_u_bar", "a_max"):
            if key not in res_t:
                raise ConfigError(f"{_where(source, f'residuals.{key}')}: missing (required when [residuals] is given)")
            x = _number(res_t[key], f"residuals.{key}", source)
            if x < 0 or (key == "a_max" and x == 0):
                raise ConfigError(f"{_where(source, f'residuals.{key}')} must be {'> 0' if key == 'a_max' else '>= 0'}, got {format_exact(x)}")
            vals[key] = x
        residuals = ResidualBounds(**vals)

    stu_t = _table(doc, "student", ("model", "dataset"), source)
    student = StudentConfig(
        model=_text(stu_t["model"], "student.model", source) if "model" in stu_t else None,
        dataset=_text(stu_t["dataset"], "student.dataset", source) if "dataset" in stu_t else None,
    )
    if student.dataset is not None and student.model is None:
        raise ConfigError(f"{_where(source, 'student.dataset')}: given without student.model")

    rep_t = _table(doc, "reporting", _REPORTING_KEYS, source)
    reporting = tuple((key, _text(rep_t[key], f"reporting.{key}", source)) for key in _REPORTING_KEYS if key in rep_t)

    return AuditConfig(
        system=SampledSystem(k1, k2, Tc),
        rho=rho,
        u_max=u_max,
        observer=observer,
        residuals=residuals,
        student=student,
        reporting=reporting,
        supplied_P=supplied_P,
        title=title,
        source=source or "<dict>",
    )


def load_audit_config(path: str | Path | None = None) -> AuditConfig:
    """Load ``path`` or, when None, the embedded ``certify.audits/paper.toml``.

    Relative paths (``[student]``, ``[certificate] P``) are taken relative to the
    config file's folder (for the embedded default: the ``certify.audits`` package).
    """
    doc, source = read_toml(path)
    config = audit_config_from_dict(doc, source)
    base = Path(path).resolve().parent if path is not None else Path(str(resources.files("certify.audits")))

    def resolve(p: str | None) -> str | None:
        return p if p is None or Path(p).is_absolute() else str(base / p)

    if config.student.model or config.student.dataset or config.supplied_P:
        config = replace(
            config,
            student=StudentConfig(model=resolve(config.student.model), dataset=resolve(config.student.dataset)),
            supplied_P=resolve(config.supplied_P),
        )
    return config


def _flag_number(raw: Any, flag: str) -> Fraction:
    try:
        x = parse_exact(raw, flag)
    except ParameterError as exc:
        raise ParameterError(str(exc)) from None
    return x


def apply_overrides(
    config: AuditConfig,
    k1: Any = None,
    k2: Any = None,
    Tc: Any = None,
    rho: tuple[Any, Any] | None = None,
) -> AuditConfig:
    """Flags override the file: ``--k1``, ``--k2``, ``--Tc``, ``--rho LO HI``; errors name the flag."""
    changed = []
    values = {"k1": config.system.k1, "k2": config.system.k2, "Tc": config.system.Tc}
    for name, raw in (("k1", k1), ("k2", k2), ("Tc", Tc)):
        if raw is None:
            continue
        x = _flag_number(raw, f"--{name}")
        if x <= 0:
            raise ParameterError(f"--{name} must be > 0, got {format_exact(x)}")
        values[name] = x
        changed.append(f"--{name} {format_exact(x)}")
    new_rho = config.rho
    if rho is not None:
        lo = _flag_number(rho[0], "--rho LO")
        hi = _flag_number(rho[1], "--rho HI")
        if lo <= 0:
            raise ParameterError(f"--rho LO must be > 0, got {format_exact(lo)}")
        if hi <= lo:
            raise ParameterError(f"--rho must satisfy LO < HI, got [{format_exact(lo)}, {format_exact(hi)}]")
        new_rho = (lo, hi)
        changed.append(f"--rho {format_exact(lo)} {format_exact(hi)}")
    if not changed:
        return config
    return replace(
        config,
        system=SampledSystem(values["k1"], values["k2"], values["Tc"]),
        rho=new_rho,
        overrides=config.overrides + tuple(changed),
    )


# --------------------------------------------------------------------------- sweep config
SWEEP_AXES = ("k1", "k2", "Tc", "rho_L")


def _axis_values(raw: Any, key: str, source: str | None) -> tuple[Fraction, ...]:
    """Either a list of exact values or {start, stop, num, spacing = "log" | "linear"}.

    Generated points are rounded to 4 significant decimal digits and then held
    exactly, so every grid point has a short decimal name ("2.154e-05").
    """
    if isinstance(raw, list):
        vals = tuple(_positive(x, f"{key}[{i}]", source) for i, x in enumerate(_list(raw, key, source)))
    elif isinstance(raw, dict):
        allowed = ("start", "stop", "num", "spacing")
        for sub in raw:
            if sub not in allowed:
                raise ConfigError(f"{_where(source, f'{key}.{sub}')}: unknown key (allowed: {', '.join(allowed)})")
        for sub in ("start", "stop", "num"):
            if sub not in raw:
                raise ConfigError(f"{_where(source, f'{key}.{sub}')}: missing")
        start = _positive(raw["start"], f"{key}.start", source)
        stop = _positive(raw["stop"], f"{key}.stop", source)
        num = raw["num"]
        if not isinstance(num, int) or isinstance(num, bool) or num < 1:
            raise ConfigError(f"{_where(source, f'{key}.num')} must be a positive integer, got {num!r}")
        spacing = raw.get("spacing", "log")
        if spacing not in ("log", "linear"):
            raise ConfigError(f"{_where(source, f'{key}.spacing')} must be \"log\" or \"linear\", got {spacing!r}")
        if num == 1:
            vals = (start,)
        else:
            out = []
            for i in range(num):
                t = i / (num - 1)
                if spacing == "log":
                    x = math.exp(math.log(float(start)) * (1 - t) + math.log(float(stop)) * t)
                else:
                    x = float(start) * (1 - t) + float(stop) * t
                exact = start if i == 0 else stop if i == num - 1 else Fraction(f"{x:.4g}")
                out.append(exact)
            vals = tuple(out)
    else:
        vals = (_positive(raw, key, source),)
    if len(set(vals)) != len(vals):
        raise ConfigError(f"{_where(source, key)} holds repeated values")
    return vals


@dataclass(frozen=True)
class SweepConfig:
    """A grid over k1, k2, Tc and rho_L; every other axis stays at its base value."""

    axes: tuple[tuple[str, tuple[Fraction, ...]], ...]
    title: str = "sweep"
    source: str = "<dict>"

    def __post_init__(self) -> None:
        names = [n for n, _ in self.axes]
        if names != list(SWEEP_AXES):
            raise ConfigError(f"sweep axes must be {SWEEP_AXES}, got {tuple(names)}")
        for name, vals in self.axes:
            if not vals or any(v <= 0 for v in vals):
                raise ConfigError(f"grid.{name} must hold positive values")

    @property
    def values(self) -> dict[str, tuple[Fraction, ...]]:
        return dict(self.axes)

    @property
    def varying(self) -> tuple[str, ...]:
        return tuple(n for n, v in self.axes if len(v) > 1)

    def points(self) -> list[dict[str, Fraction]]:
        """Every grid point in a fixed order (Tc fastest, then rho_L ... k1 slowest)."""
        import itertools

        names = [n for n, _ in self.axes]
        return [dict(zip(names, combo)) for combo in itertools.product(*(v for _, v in self.axes))]

    def __len__(self) -> int:
        n = 1
        for _, v in self.axes:
            n *= len(v)
        return n


def sweep_config_from_dict(doc: Mapping[str, Any], source: str | None = None) -> SweepConfig:
    _check_tables(doc, ("title", "system", "certificate", "grid"), source)
    title = _text(doc["title"], "title", source) if "title" in doc else (Path(source).stem if source else "sweep")
    base_sys = _table(doc, "system", ("k1", "k2", "Tc"), source)
    base_cert = _table(doc, "certificate", ("rho_L",), source)
    grid = _table(doc, "grid", SWEEP_AXES, source)
    if not grid:
        raise ConfigError(f"{_where(source, 'grid')}: missing or empty (give at least one of {', '.join(SWEEP_AXES)})")
    base = {"k1": base_sys.get("k1"), "k2": base_sys.get("k2"), "Tc": base_sys.get("Tc"), "rho_L": base_cert.get("rho_L")}
    base_key = {"k1": "system.k1", "k2": "system.k2", "Tc": "system.Tc", "rho_L": "certificate.rho_L"}
    axes = []
    for name in SWEEP_AXES:
        if name in grid:
            if base[name] is not None:
                raise ConfigError(f"{_where(source, base_key[name])}: given both as a base value and as grid.{name}")
            axes.append((name, _axis_values(grid[name], f"grid.{name}", source)))
        elif base[name] is not None:
            axes.append((name, (_positive(base[name], base_key[name], source),)))
        else:
            raise ConfigError(f"{_where(source, base_key[name])}: missing (give it or grid.{name})")
    return SweepConfig(axes=tuple(axes), title=title, source=source or "<dict>")


def load_sweep_config(path: str | Path) -> SweepConfig:
    doc, source = read_toml(path)
    return sweep_config_from_dict(doc, source)


__all__ = [
    "decimal_text",
    "AuditConfig",
    "ObserverConfig",
    "ResidualBounds",
    "StudentConfig",
    "SweepConfig",
    "REPORTING_ITEMS",
    "PAPER_OBSERVER_A",
    "SWEEP_AXES",
    "load_audit_config",
    "audit_config_from_dict",
    "apply_overrides",
    "load_sweep_config",
    "sweep_config_from_dict",
    "read_toml",
]
