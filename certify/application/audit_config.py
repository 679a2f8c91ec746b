"""The audit configuration (``audits/*.toml``), parsed into frozen, validated dataclasses.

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

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from fractions import Fraction
from importlib import resources
from pathlib import Path
from typing import Any

from certify.display import Displayed
from certify.engine.certificate import Certificate
from certify.engine.certificate import load as load_certificate
from certify.engine.region.domain import check_rho_box, clip_range, disturbance_range, gain_range
from certify.engine.system import SampledSystem
from certify.errors import CertificateFormatError, ConfigError, ParameterError
from certify.numbers import decimal_text, format_exact, parameter, parse_exact, short_text
from certify.observer.stability_map import PAPER_OBSERVER_A
from certify.tomlfile import (
    check_top_level,
    exact_value,
    list_value,
    positive_value,
    read_toml,
    rho_interval,
    string_value,
    table_of,
    where,
)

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


# --------------------------------------------------------------------------- audit config
@dataclass(frozen=True, repr=False)
class ObserverConfig(Displayed):
    """The nominal DOB of (dobcontrol)-(dob): gains L [1/s] to check and the a grid of the map."""

    L: tuple[Fraction, ...]
    a: tuple[Fraction, ...]

    def __post_init__(self) -> None:
        if not self.L or any(x <= 0 for x in self.L):
            raise ConfigError("observer.L must be a non-empty list of positive gains")
        if not self.a or any(x <= 0 for x in self.a):
            raise ConfigError("observer.a must be a non-empty list of positive plant gains")


@dataclass(frozen=True, repr=False)
class ResidualBounds(Displayed):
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


@dataclass(frozen=True, repr=False)
class PlantDomain(Displayed):
    """The declared operating domain of the deployed loop: a in [a_min, a_max] [-], d in [d_min, d_max]
    [units of x1/s], and the simulator's rate limits |da/dt| <= a_rate, |dd/dt| <= d_rate [1/s]."""

    a_range: tuple[Fraction, Fraction]
    d_range: tuple[Fraction, Fraction]
    a_rate: Fraction = Fraction(100)
    d_rate: Fraction = Fraction(1000)


@dataclass(frozen=True, repr=False)
class StudentConfig(Displayed):
    """A trained student folder and (optionally) a dataset for the empirical rho coverage; the output clip
    (alpha_L, alpha_U) of (alphaout)."""

    model: str | None = None
    dataset: str | None = None
    clip: tuple[Fraction, Fraction] | None = None
    slew: Fraction | None = None  # |alphahat_(k+1) - alphahat_k| <= slew per sample (None: no slew limit)


@dataclass(frozen=True, repr=False)
class AuditConfig(Displayed):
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
    supplied_P_label: str | None = None  # how the user named the file (never this machine's absolute path)
    student_labels: tuple[tuple[str, str], ...] = ()  # ("model", as written in the config), likewise
    plant: PlantDomain | None = None
    require_deployment: bool = False  # [audit] require_deployment: the assumption.* items decide the verdict too

    def __post_init__(self) -> None:
        """Validate like the TOML loader, so a hand-built config is as safe as a file.

        ``system`` is a :class:`SampledSystem` or a mapping with k1, k2, Tc; numbers are
        exact from strings ("1e-4"), ints and Fractions, and a float is read through its
        shortest decimal repr (0.1 -> 1/10, what was typed).  Errors name the argument and the value.
        """
        if isinstance(self.system, Mapping):
            missing = [k for k in ("k1", "k2", "Tc") if k not in self.system]
            if missing:
                raise ConfigError(
                    f"system: missing {', '.join(missing)} (expected k1, k2, Tc), got {dict(self.system)!r}"
                )
            object.__setattr__(self, "system", SampledSystem(self.system["k1"], self.system["k2"], self.system["Tc"]))
        if not isinstance(self.system, SampledSystem):
            raise ConfigError(f"system: expected a SampledSystem or a mapping with k1, k2, Tc, got {self.system!r}")
        object.__setattr__(self, "rho", _rho_pair(self.rho))
        if self.u_max is not None:
            u_max = parse_exact(self.u_max, "u_max")
            if u_max <= 0:
                raise ConfigError(f"actuator.u_max must be > 0, got {format_exact(u_max)}")
            object.__setattr__(self, "u_max", u_max)
        unknown = [k for k, _ in self.reporting if k not in _REPORTING_KEYS]
        if unknown:
            raise ConfigError(f"reporting.{unknown[0]}: unknown key")
        if self.plant is not None and self.student.clip is not None:  # the deployed loop's rho box, up front
            try:
                check_rho_box(self.plant.a_range, self.student.clip, "plant.a_range x student.clip")
            except ParameterError as exc:
                raise ConfigError(str(exc)) from None
        if self.supplied_P is not None and self.supplied_P_label is None:
            object.__setattr__(self, "supplied_P_label", str(self.supplied_P))

    def load_supplied_certificate(self) -> Certificate | None:
        """The ``[certificate] P`` file, strictly parsed (a malformed file raises, naming the key), or None."""
        if self.supplied_P is None:
            return None
        try:
            return load_certificate(self.supplied_P)
        except CertificateFormatError as exc:
            raise CertificateFormatError(f"certificate.P {self.supplied_P_label}: {exc}") from None

    @property
    def deployment(self) -> tuple | None:
        """(a_range, d_range, u_max, clip, rate limits (d, a)) when the config declares the deployed loop, else None."""
        if self.plant is None or self.student.clip is None or self.u_max is None:
            return None
        p = self.plant
        return p.a_range, p.d_range, self.u_max, self.student.clip, (p.d_rate, p.a_rate)

    @property
    def reporting_answers(self) -> dict[str, str]:
        return dict(self.reporting)

    def as_dict(self) -> dict[str, Any]:
        """Exact strings, for reports and the JSON output; files by the name the user gave, never this machine's
        absolute path (so the dict re-loads through :func:`audit_config_from_dict` from the config's folder)."""
        out: dict[str, Any] = {
            "title": self.title,
            "system": self.system.as_dict(),
            "certificate": {"rho": [format_exact(self.rho[0]), format_exact(self.rho[1])]},
        }
        if self.supplied_P is not None:
            out["certificate"]["P"] = self.supplied_P_label
        if self.u_max is not None:
            out["actuator"] = {"u_max": format_exact(self.u_max)}
        if self.observer is not None:
            out["observer"] = {
                "L": [format_exact(x) for x in self.observer.L],
                "a": [format_exact(x) for x in self.observer.a],
            }
        if self.residuals is not None:
            out["residuals"] = {k: format_exact(getattr(self.residuals, k)) for k in ("nu_bar", "eps_u_bar", "a_max")}
        labels = dict(self.student_labels)
        student: dict[str, str | list[str]] = {
            k: labels.get(k, v)
            for k, v in (("model", self.student.model), ("dataset", self.student.dataset))
            if v is not None
        }
        if self.student.clip is not None:
            student["clip"] = [format_exact(x) for x in self.student.clip]
        if self.student.slew is not None:
            student["slew"] = format_exact(self.student.slew)
        if student:
            out["student"] = student
        if self.plant is not None:
            out["plant"] = {
                "a_range": [format_exact(x) for x in self.plant.a_range],
                "d_range": [format_exact(x) for x in self.plant.d_range],
                "a_rate": format_exact(self.plant.a_rate),
                "d_rate": format_exact(self.plant.d_rate),
            }
        if self.require_deployment:
            out["audit"] = {"require_deployment": True}
        if self.reporting:
            out["reporting"] = dict(self.reporting)
        return out

    def values_text(self) -> str:
        """The values actually audited, overrides applied: "k1=10 1/s, k2=100 1/s, Tc=0.0001 s, rho in [0.1, 4]"."""
        s, d = self.system, short_text
        return f"k1={d(s.k1)} 1/s, k2={d(s.k2)} 1/s, Tc={d(s.Tc)} s, rho in [{d(self.rho[0])}, {d(self.rho[1])}]"

    def describe(self) -> str:
        """One line naming the config and the values audited, for figure captions and report headers."""
        extra = f" (overridden: {', '.join(self.overrides)})" if self.overrides else ""
        return f"{self.source}{extra}: {self.values_text()}"


def _rho_pair(rho: Any) -> tuple[Fraction, Fraction]:
    """(lo, hi) exactly, 0 < lo < hi; the error names rho and shows what was given."""
    if isinstance(rho, (str, bytes)) or not isinstance(rho, (tuple, list)) or len(rho) != 2:
        raise ConfigError(f"rho: expected two numbers lo < hi, got {rho!r}")
    try:
        lo, hi = parse_exact(rho[0], "rho lower end"), parse_exact(rho[1], "rho upper end")
    except ParameterError as exc:
        raise ConfigError(f"rho: {exc}") from None
    if lo <= 0 or hi <= lo:
        shown = tuple(
            x if isinstance(x, (str, int)) else decimal_text(Fraction(x)) if isinstance(x, Fraction) else x for x in rho
        )
        raise ConfigError(f"rho: expected two numbers 0 < lo < hi, got {shown!r}")
    try:  # the supported domain of every rho end, as for --rho
        return parameter(lo, "rho lower end"), parameter(hi, "rho upper end")
    except ParameterError as exc:
        raise ConfigError(f"rho: {exc}") from None


_AUDIT_TABLES = (
    "title",
    "system",
    "certificate",
    "actuator",
    "plant",
    "observer",
    "residuals",
    "student",
    "audit",
    "reporting",
)


def _domain_pair(check, raw: Any, key: str, source: str | None, entry) -> tuple[Fraction, Fraction]:
    """A pair of the declared domain: each entry exactly (``entry`` validates it), then the pair's own
    rule (certify.engine.region.domain: a_min <= a_max, alpha_L < alpha_U, ...); errors name ``key``."""
    values = [entry(x, f"{key}[{i}]", source) for i, x in enumerate(list_value(raw, key, source, 2))]
    if len(values) != 2:
        raise ConfigError(f"{where(source, key)} must be [low, high], got {len(values)} values")
    try:
        return check(values, key)
    except ParameterError as exc:
        raise ConfigError(f"{source}: {exc}" if source else str(exc)) from None


def _plant(doc: Mapping[str, Any], source: str | None) -> PlantDomain | None:
    if "plant" not in doc:
        return None
    t = table_of(doc, "plant", ("a_range", "d_range", "a_rate", "d_rate"), source)
    for key in ("a_range", "d_range"):
        if key not in t:
            raise ConfigError(f"{where(source, f'plant.{key}')}: missing (required when [plant] is given)")
    a_range = _domain_pair(gain_range, t["a_range"], "plant.a_range", source, positive_value)
    d_range = _domain_pair(disturbance_range, t["d_range"], "plant.d_range", source, exact_value)
    rates = {k: positive_value(t[k], f"plant.{k}", source) for k in ("a_rate", "d_rate") if k in t}
    return PlantDomain(a_range=a_range, d_range=d_range, **rates)


def _clip(raw: Any, source: str | None) -> tuple[Fraction, Fraction]:
    return _domain_pair(clip_range, raw, "student.clip", source, positive_value)


def _slew(raw: Any, source: str | None) -> Fraction:
    x = exact_value(raw, "student.slew", source)
    if x < 0:
        raise ConfigError(f"{where(source, 'student.slew')} must be >= 0 (per sample), got {format_exact(x)}")
    return x


def _require_deployment(doc: Mapping[str, Any], source: str | None) -> bool:
    t = table_of(doc, "audit", ("require_deployment",), source)
    value = t.get("require_deployment", False)
    if not isinstance(value, bool):
        raise ConfigError(f"{where(source, 'audit.require_deployment')} must be true or false, got {value!r}")
    return value


def _system_table(doc: Mapping[str, Any], source: str | None) -> SampledSystem:
    sys_t = table_of(doc, "system", ("k1", "k2", "Tc"), source)
    for key in ("k1", "k2", "Tc"):
        if key not in sys_t:
            raise ConfigError(f"{where(source, f'system.{key}')}: missing (required)")
    k1 = positive_value(sys_t["k1"], "system.k1", source)
    k2 = positive_value(sys_t["k2"], "system.k2", source)
    Tc = positive_value(sys_t["Tc"], "system.Tc", source)
    return SampledSystem(k1, k2, Tc)


def _certificate_table(doc: Mapping[str, Any], source: str | None) -> tuple[tuple[Fraction, Fraction], str | None]:
    """([certificate] rho, its optional P file): rho = [rho_L, rho_U] inside the supported domain."""
    cert_t = table_of(doc, "certificate", ("rho", "P"), source)
    supplied_P = string_value(cert_t["P"], "certificate.P", source) if "P" in cert_t else None
    if "rho" not in cert_t:
        raise ConfigError(f'{where(source, "certificate.rho")}: missing (required, e.g. rho = ["0.1", "4"])')
    rho_raw = list_value(cert_t["rho"], "certificate.rho", source, 2)
    if len(rho_raw) != 2:
        raise ConfigError(f"{where(source, 'certificate.rho')} must be [rho_L, rho_U], got {len(rho_raw)} values")
    rho = rho_interval(
        exact_value(rho_raw[0], "certificate.rho[0]", source),
        exact_value(rho_raw[1], "certificate.rho[1]", source),
        where(source, "certificate.rho"),
    )
    for end, value in zip(("[0]", "[1]"), rho):  # the supported domain, as for --rho (before any work)
        try:
            parameter(value, f"certificate.rho{end}")
        except ParameterError as exc:
            raise ConfigError(f"{source}: {exc}" if source else str(exc)) from None
    return rho, supplied_P


def _observer_table(doc: Mapping[str, Any], source: str | None) -> ObserverConfig | None:
    if "observer" not in doc:
        return None
    obs_t = table_of(doc, "observer", ("L", "a"), source)
    if "L" not in obs_t:
        raise ConfigError(f"{where(source, 'observer.L')}: missing (required when [observer] is given)")
    L = tuple(
        positive_value(x, f"observer.L[{i}]", source)
        for i, x in enumerate(list_value(obs_t["L"], "observer.L", source))
    )
    a_raw = obs_t.get("a", list(PAPER_OBSERVER_A))
    a = tuple(
        positive_value(x, f"observer.a[{i}]", source) for i, x in enumerate(list_value(a_raw, "observer.a", source))
    )
    return ObserverConfig(L=L, a=a)


def _residuals_table(doc: Mapping[str, Any], source: str | None) -> ResidualBounds | None:
    if "residuals" not in doc:
        return None
    res_t = table_of(doc, "residuals", ("nu_bar", "eps_u_bar", "a_max"), source)
    vals = {}
    for key in ("nu_bar", "eps_u_bar", "a_max"):
        if key not in res_t:
            raise ConfigError(f"{where(source, f'residuals.{key}')}: missing (required when [residuals] is given)")
        x = exact_value(res_t[key], f"residuals.{key}", source)
        if x < 0 or (key == "a_max" and x == 0):
            raise ConfigError(
                f"{where(source, f'residuals.{key}')} must be {'> 0' if key == 'a_max' else '>= 0'}, got {format_exact(x)}"
            )
        vals[key] = x if x == 0 else positive_value(res_t[key], f"residuals.{key}", source)  # the supported domain
    return ResidualBounds(**vals)


def _student_table(doc: Mapping[str, Any], source: str | None) -> StudentConfig:
    stu_t = table_of(doc, "student", ("model", "dataset", "clip", "slew"), source)
    student = StudentConfig(
        model=string_value(stu_t["model"], "student.model", source) if "model" in stu_t else None,
        dataset=string_value(stu_t["dataset"], "student.dataset", source) if "dataset" in stu_t else None,
        clip=_clip(stu_t["clip"], source) if "clip" in stu_t else None,
        slew=_slew(stu_t["slew"], source) if "slew" in stu_t else None,
    )
    if student.dataset is not None and student.model is None:
        raise ConfigError(f"{where(source, 'student.dataset')}: given without student.model")
    return student


def audit_config_from_dict(doc: Mapping[str, Any], source: str | None = None) -> AuditConfig:
    """Validate a parsed TOML document; see ``audits/README.md`` for the keys (one reader per table, in order)."""
    check_top_level(doc, _AUDIT_TABLES, source)
    title = (
        string_value(doc["title"], "title", source) if "title" in doc else (Path(source).stem if source else "audit")
    )
    system = _system_table(doc, source)
    rho, supplied_P = _certificate_table(doc, source)
    act_t = table_of(doc, "actuator", ("u_max",), source)
    u_max = positive_value(act_t["u_max"], "actuator.u_max", source) if "u_max" in act_t else None
    observer = _observer_table(doc, source)
    residuals = _residuals_table(doc, source)
    student = _student_table(doc, source)
    rep_t = table_of(doc, "reporting", _REPORTING_KEYS, source)
    reporting = tuple(
        (key, string_value(rep_t[key], f"reporting.{key}", source)) for key in _REPORTING_KEYS if key in rep_t
    )
    return AuditConfig(
        system=system,
        rho=rho,
        u_max=u_max,
        observer=observer,
        residuals=residuals,
        student=student,
        reporting=reporting,
        supplied_P=supplied_P,
        title=title,
        source=source or "<dict>",
        plant=_plant(doc, source),
        require_deployment=_require_deployment(doc, source),
    )


def load_audit_config(path: str | Path | None = None) -> AuditConfig:
    """Load ``path`` or, when None, the embedded ``certify.audits/paper.toml``.

    Relative paths (``[student]``, ``[certificate] P``) are taken relative to the
    config file's folder (for the embedded default: the ``certify.audits`` package).
    Every named file must exist, and a supplied P must parse, before any work starts.
    """
    doc, source = read_toml(path)
    config = audit_config_from_dict(doc, source)
    base = Path(path).resolve().parent if path is not None else Path(str(resources.files("certify.audits")))

    def resolve(p: str | None) -> str | None:
        return p if p is None or Path(p).is_absolute() else str(base / p)

    given = {
        "student.model": config.student.model,
        "student.dataset": config.student.dataset,
        "certificate.P": config.supplied_P,
    }
    if any(given.values()):
        config = replace(
            config,
            student=replace(
                config.student, model=resolve(config.student.model), dataset=resolve(config.student.dataset)
            ),
            supplied_P=resolve(config.supplied_P),
            supplied_P_label=config.supplied_P
            if path is not None or config.supplied_P is None
            else f"audits/{config.supplied_P}",
            student_labels=tuple(
                (k, v)
                for k, v in (("model", config.student.model), ("dataset", config.student.dataset))
                if v is not None
            ),
        )
    resolved = {
        "student.model": config.student.model,
        "student.dataset": config.student.dataset,
        "certificate.P": config.supplied_P,
    }
    for key, value in resolved.items():
        if value is not None and not Path(value).exists():
            raise ConfigError(f"{source}: {key} {given[key]}: no such file or folder")
    config.load_supplied_certificate()  # a malformed P file is bad input, reported before any work
    return config


def apply_overrides(
    config: AuditConfig,
    k1: Any = None,
    k2: Any = None,
    Tc: Any = None,
    rho: tuple[Any, Any] | None = None,
    *,
    python_names: bool = False,
) -> AuditConfig:
    """Flags override the file: ``--k1``, ``--k2``, ``--Tc``, ``--rho LO HI``; errors name the flag and the value
    (with ``python_names``: the Python argument, ``k1`` ... ``rho[0]``, as :func:`certify.audit` takes them)."""
    flag = (lambda name: name) if python_names else (lambda name: f"--{name}")
    lo_name, hi_name = ("rho[0]", "rho[1]") if python_names else ("--rho LO", "--rho HI")
    changed = []
    values = {"k1": config.system.k1, "k2": config.system.k2, "Tc": config.system.Tc}
    for name, raw in (("k1", k1), ("k2", k2), ("Tc", Tc)):
        if raw is None:
            continue
        values[name] = parameter(raw, flag(name))
        changed.append(f"--{name} {short_text(values[name])}")
    new_rho = config.rho
    if rho is not None:
        lo, hi = parameter(rho[0], lo_name), parameter(rho[1], hi_name)
        if hi <= lo:
            order = "rho[0] < rho[1]" if python_names else "LO < HI"
            raise ParameterError(f"{flag('rho')} must satisfy {order}, got [{rho[0]}, {rho[1]}]")
        new_rho = (lo, hi)
        changed.append(f"--rho {short_text(lo)} {short_text(hi)}")
    if not changed:
        return config
    return replace(
        config,
        system=SampledSystem(values["k1"], values["k2"], values["Tc"]),
        rho=new_rho,
        overrides=config.overrides + tuple(changed),
    )


__all__ = [
    "AuditConfig",
    "ObserverConfig",
    "PlantDomain",
    "ResidualBounds",
    "StudentConfig",
    "REPORTING_ITEMS",
    "PAPER_OBSERVER_A",
    "load_audit_config",
    "audit_config_from_dict",
    "apply_overrides",
]
