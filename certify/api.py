"""The Python API: what a notebook user calls (re-exported by ``certify``), for every certificate kind.

>>> import certify
>>> certify.audit()                                           # the paper's configuration, checklist and verdict
>>> system = certify.SampledSystem.paper()                    # or certify.AffineSystem(A0, A1), or a system file
>>> certify.decide(system, ("0.1", "4"))                      # the class ladder on one interval -> Result
>>> certify.decide(system, ("0.1", "4"), kind="sos6")         # one kind of certify.engine.registry
>>> certify.decide(system, ("0.1", "4"), delta="1e-3")        # ... and, under a rate bound, the rate class
>>> certify.max_interval(system, "0.1")                       # largest exactly verified rho_U
>>> certify.jsr([[["1/2", "1"], ["0", "1/2"]], [["1/2", "0"], ["1", "1/2"]]])
>>> certify.region(clip=("0.5", "2"))                         # the deployed loop on the paper's declared domain
>>> certify.verify("build/audit/certificate.json")            # any certificate file or object -> Verification

Every number is read exactly: strings ("1e-4" is 1/10000), ints and Fractions as they are, and a float
through its shortest decimal repr (0.1 -> 1/10, what was typed).  Bad input raises a
:class:`certify.errors.CertifyError` whose one line names the Python argument and the value
(``rho: expected lo < hi, got (4, 0.1)``).  Today's names stay: :func:`certify_interval` (the quadratic kind on
the paper's loop) and ``max_interval(rho_lo, k1=..., ...)``.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path

from certify.application.audit_config import AuditConfig, apply_overrides, load_audit_config
from certify.application.deployed_loop import DeployedLoopResult, deployed_loop
from certify.auditing.run import AuditResult, run_audit
from certify.engine import classes, registry
from certify.engine import decide as quadratic_decide
from certify.engine.affine import AffineSystem
from certify.engine.budget import Budget
from certify.engine.decide import CertifyResult
from certify.engine.frozen import frozen_schur_exact
from certify.engine.interval import IntervalSearch
from certify.engine.jsr.file import parse_matrix
from certify.engine.jsr.ladder import DEFAULT_SECONDS as JSR_SECONDS
from certify.engine.jsr.ladder import JsrResult, jsr_ladder
from certify.engine.jsr.matrix_set import MatrixSet
from certify.engine.protocol import Result, Verification
from certify.engine.region.domain import check_rho_box, clip_range, gain_range
from certify.engine.system import PAPER_GAINS, SampledSystem
from certify.engine.system_file import load_system
from certify.errors import CertifyError, ParameterError
from certify.numbers import nonnegative, parameter, parse_exact
from certify.verdict import Verdict

#: a number as the API reads it: decimal or rational text, an int, a Fraction, a float (by its shortest repr)
Number = str | int | float | Fraction
#: a pair (lo, hi) of numbers
Pair = tuple[Number, Number] | list[Number]
#: a system: the paper's loop, an affine family A0 + rho A1, or the path of a system file (JSON or TOML)
SystemLike = SampledSystem | AffineSystem | str | os.PathLike[str]
#: a certificate object of any registered kind, or the path of a certificate file
CertificateLike = str | os.PathLike[str] | object

_OVERRIDES = ("k1", "k2", "Tc", "rho")
registry.show_all()  # every result the API returns shows itself on one line (certify.display)
AUTO = "auto"


def _shown(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _path(value: object, name: str) -> Path:
    """A file path given as ``str`` or ``os.PathLike`` of a str (bytes paths are refused, like bytes numbers)."""
    if isinstance(value, (str, os.PathLike)):
        text = os.fspath(value)
        if isinstance(text, str) and text.strip():
            return Path(text)
    raise ParameterError(f"{name} must be a path (a str or os.PathLike), got {type(value).__name__} {_shown(value)}")


def _pair(value: object, name: str) -> tuple[Number, Number]:
    """Two numbers (lo, hi) as a tuple or list: not a string, a mapping, a set or one number."""
    if not isinstance(value, (tuple, list)) or len(value) != 2:
        raise ParameterError(f"{name} must be a pair (lo, hi) of numbers, got {type(value).__name__} {_shown(value)}")
    return value[0], value[1]


def _interval(value: object, name: str = "rho") -> tuple[Fraction, Fraction]:
    """An exact (lo, hi) with lo < hi; the error names the Python argument: ``rho: expected lo < hi, got (4, 0.1)``."""
    a, b = _pair(value, name)
    lo, hi = parse_exact(a, f"{name}[0]"), parse_exact(b, f"{name}[1]")
    if not lo < hi:
        raise ParameterError(f"{name}: expected lo < hi, got ({_plain(a)}, {_plain(b)})")
    return lo, hi


def _plain(x: object) -> str:
    return str(x) if isinstance(x, (str, int, float, Fraction)) else _shown(x)


def _flag(value: object, name: str) -> bool:
    if not isinstance(value, bool):
        raise ParameterError(f"{name} must be True or False, got {type(value).__name__} {_shown(value)}")
    return value


def load_config(path: str | os.PathLike[str] | None = None) -> AuditConfig:
    """An audit config from a TOML file, or the embedded paper config when ``path`` is None."""
    return load_audit_config(None if path is None else _path(path, "path"))


def audit(
    config: AuditConfig | str | os.PathLike[str] | None = None,
    *,
    figures: bool = False,
    k1: Number | None = None,
    k2: Number | None = None,
    Tc: Number | None = None,
    rho: Pair | None = None,
    **unknown: object,
) -> AuditResult:
    """Run the audit checklist.  ``config``: None (the paper's), a TOML path or an :class:`AuditConfig`;
    ``k1``, ``k2``, ``Tc``, ``rho=(lo, hi)`` override it, as on the command line; ``figures`` also computes the
    report's figure data.  Bad input raises a :class:`certify.errors.CertifyError` naming the argument."""
    if unknown:
        raise ParameterError(f"audit: unknown override {sorted(unknown)[0]!r} (allowed: {', '.join(_OVERRIDES)})")
    _flag(figures, "figures")
    cfg = (
        config
        if isinstance(config, AuditConfig)
        else load_audit_config(None if config is None else _path(config, "config"))
    )
    if rho is not None:
        _interval(rho, "rho")  # the order first, in the Python argument's words
    cfg = apply_overrides(cfg, k1=k1, k2=k2, Tc=Tc, rho=None if rho is None else _pair(rho, "rho"), python_names=True)
    return run_audit(cfg, figures=figures)


def _system(system: object, name: str = "system") -> SampledSystem | AffineSystem:
    if isinstance(system, (SampledSystem, AffineSystem)):
        return system
    if isinstance(system, (str, os.PathLike)):
        try:
            return load_system(_path(system, name)).system
        except CertifyError as exc:  # the file's own one-line error, prefixed by the Python argument
            raise type(exc)(f"{name}: {exc}") from None
    raise ParameterError(
        f"{name} must be a SampledSystem, an AffineSystem or a system file path, got {type(system).__name__} "
        f"{_shown(system)}"
    )


def _delta(delta: Number | None) -> Fraction | None:
    return None if delta is None else nonnegative(delta, "delta")


def _kind_name(kind: object, allowed: Sequence[str]) -> str:
    if isinstance(kind, str) and kind in allowed:
        return kind
    raise ParameterError(f"kind: expected one of {', '.join(allowed)}, got {_shown(kind)}")


def _deciding_kinds() -> list[str]:
    return [AUTO] + [k.name for k in registry.REGISTRY.values() if k.solve is not None]


def decide(system: SystemLike, rho: Pair, kind: str = AUTO, delta: Number | None = None) -> Result:
    """Decide stability on rho = (lo, hi) for every rho sequence in it (under ``delta``: every sequence whose
    steps stay within |rho_(k+1) - rho_k| <= delta).  One :class:`certify.engine.protocol.Result`: ``verdict``
    from the exact check only, ``claimed`` the solver's word, ``certificate``, ``verification``, ``search``.

    ``kind="auto"``: the class ladder (quadratic, sos4, sos6, sos8, then rate when ``delta`` is given), the first
    certified result; when none certifies, a proof that none can (a frozen-unstable end, or a switching product
    proved in ball arithmetic) refutes.  Any other name of :mod:`certify.engine.registry` runs that kind alone.
    """
    name = _kind_name(kind, _deciding_kinds())
    family, interval, rate = _system(system), _interval(rho, "rho"), _delta(delta)
    if name != AUTO:
        chosen = registry.get(name)
        if chosen.needs_delta and rate is None:
            raise ParameterError(f"delta: the {name!r} kind needs a rate bound, got None")
        return chosen.decide(family, interval, delta=rate, refute=True)
    result: Result | None = None
    for cls in classes.select(None, rate):
        if not cls.kind.accepts(family):
            continue
        result = cls.kind.decide(family, interval, delta=cls.delta)
        if result.verdict is Verdict.CERTIFIED:
            return result
    refuted = _refutation(family, interval)
    if refuted is not None:
        return refuted
    if result is None:  # no class of the ladder takes this system (never for the built-in kinds)
        raise ParameterError(f"system: no certificate kind decides a {type(family).__name__}")
    return result


def _refutation(system: SampledSystem | AffineSystem, interval: tuple[Fraction, Fraction]) -> Result | None:
    """A proof that no class certifies: the ladder's (frozen ends, a proved switching witness) where the witness
    kind takes the system, else a frozen-unstable end or the ``jsr`` kind's proved lower bound > 1."""
    if registry.get("witness").accepts(system):
        return classes.refutation(system, *interval)
    for end in interval:
        if not frozen_schur_exact(system, end):
            reason = f"A({end}) is not Schur stable (exact Schur-Cohn test)"
            return classes.refuted(interval, reason, {"kind": "frozen", "rho": str(end)})
    found = registry.get("jsr").decide(system, interval)
    return found if found.verdict is Verdict.REFUTED else None


def max_interval(
    system: SystemLike | Number | None = None,
    rho_lo: Number | None = None,
    kind: str = "quadratic",
    delta: Number | None = None,
    *,
    budget: float | None = None,
    k1: Number = PAPER_GAINS["k1"],
    k2: Number = PAPER_GAINS["k2"],
    Tc: Number = PAPER_GAINS["Tc"],
) -> IntervalSearch:
    """The largest rho_U with an exactly verified certificate of ``kind`` on [rho_lo, rho_U] (default rho_lo 0.1).

    ``kind``: a registry kind with a maximal-interval search (quadratic, sos4, sos6, sos8, rate with ``delta``,
    convex4, convex6, convex8).  ``budget``: seconds (then the search stops and says so).  Today's form ``max_interval(rho_lo,
    k1=..., k2=..., Tc=...)`` (a number first) searches the paper's loop at those gains.
    """
    if system is None or isinstance(system, (int, float, Fraction)) or _is_number_text(system):
        first = system if isinstance(system, (str, int, float, Fraction)) else None  # today's form: rho_lo first
        rho_lo = first if first is not None else rho_lo
        family: SampledSystem | AffineSystem = SampledSystem(k1, k2, Tc)
    else:
        family = _system(system)
    searching = [k.name for k in registry.REGISTRY.values() if k.reach is not None]
    chosen = registry.get(_kind_name(kind, searching))
    rate = _delta(delta)
    if chosen.needs_delta and rate is None:
        raise ParameterError(f"delta: the {chosen.name!r} kind needs a rate bound, got None")
    lo = parse_exact("0.1" if rho_lo is None else rho_lo, "rho_lo")
    if isinstance(family, SampledSystem):
        lo = parameter(lo, "rho_lo")
    limit = None if budget is None else Budget(_seconds(budget), label="certify.max_interval")
    return chosen.max_interval(family, lo, limit, delta=rate)


def _is_number_text(value: object) -> bool:
    """Today's form ``max_interval("0.1")``: a str that names no file (no folder, no .json/.toml) is rho_lo."""
    if not isinstance(value, str):
        return False
    return not any(sep in value for sep in ("/", os.sep)) and not value.lower().endswith((".json", ".toml"))


def _seconds(value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
        raise ParameterError(f"budget: expected seconds > 0, got {_shown(value)}")
    return float(value)


def certify_interval(
    rho_lo: Number,
    rho_hi: Number,
    *,
    k1: Number = PAPER_GAINS["k1"],
    k2: Number = PAPER_GAINS["k2"],
    Tc: Number = PAPER_GAINS["Tc"],
    system: SampledSystem | AffineSystem | None = None,
) -> CertifyResult:
    """Today's name: decide [rho_lo, rho_hi] with the quadratic kind (Theorem 1, eq. lmi), certified only by the
    exact check (:func:`decide` with ``kind="quadratic"`` returns the same verdict as a :class:`Result`)."""
    lo, hi = parse_exact(rho_lo, "rho_lo"), parse_exact(rho_hi, "rho_hi")
    if hi <= lo:
        raise ParameterError(f"rho_hi must be > rho_lo, got [{_shown(rho_lo)}, {_shown(rho_hi)}]")
    family = SampledSystem(k1, k2, Tc) if system is None else _system(system)
    if isinstance(family, SampledSystem):
        lo, hi = parameter(lo, "rho_lo"), parameter(hi, "rho_hi")
    return quadratic_decide.certify_interval(family, lo, hi)


Matrix = Sequence[Sequence[Number]]


def jsr(
    matrices: MatrixSet | Sequence[Matrix] | AffineSystem,
    rho: Pair | None = None,
    *,
    seconds: float = JSR_SECONDS,
    degree: int | None = None,
) -> JsrResult:
    """The joint spectral radius of a matrix set (``certify jsr``): a proved lower bound, an exact value when an
    invariant polytope proves it, else proved upper bounds of increasing degree.  ``matrices``: a
    :class:`MatrixSet`, a list of square matrices of exact numbers, or an :class:`AffineSystem` with ``rho``
    (its two vertices A(lo), A(hi))."""
    if isinstance(matrices, AffineSystem):
        if rho is None:
            raise ParameterError("rho: an AffineSystem's JSR needs its interval (lo, hi), got None")
        lo, hi = _interval(rho, "rho")
        chosen = MatrixSet(matrices.vertices(lo, hi), {"kind": "affine", "rho": [str(lo), str(hi)]})
    elif isinstance(matrices, MatrixSet):
        chosen = matrices
    elif isinstance(matrices, (list, tuple)) and matrices:
        chosen = MatrixSet(tuple(parse_matrix(M, f"matrices[{i}]") for i, M in enumerate(matrices)))
    else:
        raise ParameterError(
            f"matrices: expected a MatrixSet, a list of square matrices or an AffineSystem, got {_shown(matrices)}"
        )
    if degree is not None and (isinstance(degree, bool) or not isinstance(degree, int) or degree < 2 or degree % 2):
        raise ParameterError(f"degree: expected an even integer >= 2, got {_shown(degree)}")
    return jsr_ladder(chosen, seconds=_seconds(seconds), degree=degree)


def region(
    config: AuditConfig | str | os.PathLike[str] | None = None,
    *,
    clip: Pair | None = None,
    a: Pair | None = None,
    falsify: bool = False,
) -> DeployedLoopResult:
    """The deployed loop (``certify region``) on the config's declared domain: the rho box of the clip, the
    recommended clip, the regional certificate, the dwell time.  Specific to the paper's plant (its saturation
    and clip define the region).  ``clip``/``a`` override the config's; ``falsify`` also runs the simulation."""
    _flag(falsify, "falsify")
    cfg = config if isinstance(config, AuditConfig) else load_config(config)
    plant = cfg.plant
    gains = gain_range(_pair(a, "a"), "a") if a is not None else None if plant is None else plant.a_range
    chosen = clip_range(_pair(clip, "clip"), "clip") if clip is not None else cfg.student.clip
    if plant is None or gains is None or chosen is None or cfg.u_max is None:
        raise ParameterError(f"config: {cfg.source} declares no deployed loop (plant a_range, student clip, u_max)")
    check_rho_box(gains, chosen, "a x clip")
    r = cfg.residuals
    return deployed_loop(
        cfg.system,
        gains,
        plant.d_range,
        cfg.u_max,
        chosen,
        (plant.d_rate, plant.a_rate),
        None if r is None else (r.nu_bar, r.eps_u_bar),
        box_certifier=classes.certifier(refute=True),
        falsify=falsify,
        tradeoff_points=0,
    )


def verify(cert_or_path: CertificateLike) -> Verification:
    """Re-check a certificate (object or file, any kind of :mod:`certify.engine.registry`) exactly, no solver.

    Returns the kind's verification (``ExactVerification`` for a quadratic certificate); ``.valid`` decides.
    """
    if isinstance(cert_or_path, (str, os.PathLike, bytes)):
        return registry.check(registry.read(_path(cert_or_path, "cert_or_path"))[1])
    if not registry.is_certificate(cert_or_path):
        raise ParameterError(
            "cert_or_path must be a certificate object or the path of a certificate file, got "
            f"{type(cert_or_path).__name__} {_shown(cert_or_path)}"
        )
    return registry.check(cert_or_path)


__all__ = [
    "audit",
    "certify_interval",
    "decide",
    "jsr",
    "load_config",
    "max_interval",
    "region",
    "verify",
]
