"""Every numerical claim of the paper, as data, in one place.

Each :class:`Claim` names where the claim is (section, equation or table), what
the paper says, how certify computes its own value (the ``measure`` key of
``paper_checks.measure``), the tolerance and why.  Explanations of differences
live with the claim (``explain``) and may quote measured values by name, so a
reader can check them against the run.

Tolerances, in general:
* ``PRINTED`` -- the paper's printed digits: half a unit of the last printed
  digit, relative to the value (the paper rounds, so that is the most it can mean);
* ``SIM`` (2 %) -- closed-loop numbers produced by an independent implementation of
  the same sampled model: the paper's Simulink runs pass the disturbance through
  rate limiters whose slope is not printed, so a few per cent is what "the same
  experiment" can promise;
* ``LEARNED`` -- numbers that depend on the paper's trained network and unreleased
  dataset: compared by shape (orderings, ratios), never digit by digit.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Claim:
    id: str
    where: str  # section / equation label / table label
    text: str  # the claim, as the paper states it
    paper: Any  # the paper's value (number, bool, or short text)
    measure: str  # key of the measured quantity in paper_checks.measure
    kind: str = "rel"  # rel | abs | bool | le | ge | text
    tol: float = 0.0
    why_tol: str = ""
    explain: str = ""  # why ours may differ: specific and checkable; {name} fields are filled from measurements
    learned: bool = False  # depends on the paper's trained network / unreleased data

    def __post_init__(self) -> None:
        if self.kind not in {"rel", "abs", "bool", "le", "ge", "text"}:
            raise ValueError(f"claim {self.id}: unknown kind {self.kind!r}")


def printed(value: float, decimals: int | None = None, sig: int | None = None) -> float:
    """Relative half-unit of the last printed digit of ``value``."""
    if decimals is not None:
        return 0.5 * 10 ** (-decimals) / abs(value)
    assert sig is not None
    import math

    exponent = math.floor(math.log10(abs(value)))
    return 0.5 * 10 ** (exponent - sig + 1) / abs(value)


SIM = 0.02
SIM_WHY = "independent implementation of the same sampled model; disturbance rate limiters unprinted"
STEP_NOTE = (
    "the paper's Simulink disturbance passes a rate limiter of unprinted slope; certify applies the "
    "documented schedule of certify.sim.schedules"
)
STUDENT_NOTE = (
    "depends on the paper's trained 64-32 network and its unreleased original-timing dataset; certify trains "
    "its own student with the same architecture, labels and loss on its own expert data"
)

CLAIMS: tuple[Claim, ...] = (
    # ---------------- Section 6: the numerical certificate ----------------
    Claim("cert.interval", "Sec. 6, (certinterval)", "endpoint LMIs feasible for rho in [0.1, 4] (k1=10, k2=100, Tc=1e-4)",
          True, "cert_interval_certified", kind="bool", why_tol="exact rational verification of a solver's P"),
    Claim("cert.lambda_min_P", "Sec. 6, (Pnum)", "minimum eigenvalue of the printed P", 3.5215e5, "pnum_lambda_min",
          tol=printed(3.5215e5, sig=5), why_tol="five printed significant digits"),
    Claim("cert.margin_lo", "Sec. 6, (Pnum)", "lambda_min(P - A_d^T P A_d) at rho = 0.1", 200.82, "pnum_margin_lo",
          tol=printed(200.82, decimals=2), why_tol="two printed decimals",
          explain="P is printed to 4 decimals times 1e6 (entries rounded by up to 50); with the printed P the margin is {pnum_margin_lo:.4f}"),
    Claim("cert.margin_hi", "Sec. 6, (Pnum)", "lambda_min(P - A_d^T P A_d) at rho = 4", 670.74, "pnum_margin_hi",
          tol=printed(670.74, decimals=2), why_tol="two printed decimals",
          explain="P is printed to 4 decimals times 1e6 (entries rounded by up to 50); with the printed P the margin is {pnum_margin_hi:.4f}"),
    Claim("cert.gamma", "Sec. 6", "contraction factor gamma of the printed P", 0.99983295, "pnum_gamma",
          tol=printed(0.99983295, decimals=8), why_tol="eight printed decimals"),
    Claim("cert.pnum_valid", "Sec. 6, (Pnum)", "the printed P is a valid certificate for [0.1, 4]", True, "pnum_exact_valid",
          kind="bool", why_tol="exact rational check of the printed P"),
    Claim("cert.coverage", "Sec. 6", "fraction of valid histories with rho in [0.1, 4] on an independent dataset", 0.999312,
          "coverage", kind="ge", tol=0.99, why_tol="issue aim: coverage above 99% for the paper's interval",
          explain=STUDENT_NOTE + "; ours is {coverage:.6f}", learned=True),
    # ---------------- Section 7.2: observer behaviour ----------------
    Claim("obs.monotone_a", "Sec. 7.2", "at d: 0->1, L=19000, observer RMSE decreases as a increases", True,
          "obs_monotone_in_a", kind="bool"),
    Claim("obs.rmse_a0.1_L19000", "Sec. 7.2", "RMSE at a=0.1, d:0->1, L=19000", 0.02423, "obs_rmse[0.1,1,19000]", tol=SIM, why_tol=SIM_WHY, explain=STEP_NOTE),
    Claim("obs.rmse_a1_L19000", "Sec. 7.2", "RMSE at a=1, d:0->1, L=19000", 0.002246, "obs_rmse[1,1,19000]", tol=SIM, why_tol=SIM_WHY, explain=STEP_NOTE),
    Claim("obs.rmse_a2_L19000", "Sec. 7.2", "RMSE at a=2, d:0->1, L=19000", 0.001119, "obs_rmse[2,1,19000]", tol=SIM, why_tol=SIM_WHY, explain=STEP_NOTE),
    Claim("obs.rmse_a0.1_L100", "Sec. 7.2", "RMSE at a=0.1, d:0->1, L=100", 0.04185, "obs_rmse[0.1,1,100]", tol=SIM, why_tol=SIM_WHY, explain=STEP_NOTE),
    Claim("obs.rms_u_a0.1_L100", "Sec. 7.2", "control RMS at a=0.1, d:0->1, L=100", 19.87, "obs_rms_u[0.1,1,100]", tol=SIM, why_tol=SIM_WHY, explain=STEP_NOTE),
    Claim("obs.rms_u_a0.1_L19000", "Sec. 7.2", "control RMS at a=0.1, d:0->1, L=19000", 23.81, "obs_rms_u[0.1,1,19000]", tol=SIM, why_tol=SIM_WHY, explain=STEP_NOTE),
    Claim("obs.max_u_a0.1_L100", "Sec. 7.2", "peak control at a=0.1, d:0->1, L=100", 57.92, "obs_max_u[0.1,1,100]", tol=SIM, why_tol=SIM_WHY, explain=STEP_NOTE),
    Claim("obs.max_u_a0.1_L19000", "Sec. 7.2", "peak control at a=0.1, d:0->1, L=19000", 110.17, "obs_max_u[0.1,1,19000]", tol=SIM, why_tol=SIM_WHY, explain=STEP_NOTE),
    Claim("obs.L20000_boundary", "Sec. 7.2", "L=20000 diverges for every tested a<1 and stays stable for every tested a>=1", True,
          "obs_L20000_boundary", kind="bool"),
    Claim("obs.map_boundary", "Sec. 7.2 / observer map", "exact sampled DOB closed loop: L=20000 unstable for all tested a<1, stable for a>=1; L=19000 stable everywhere",
          True, "obs_map_agrees", kind="bool"),
    # ---------------- Table tab:observer_regimes ----------------
    *(
        Claim(f"tab_observer.a{a}_d{d}_L{L}", "Table tab:observer_regimes", f"observer RMSE, a={a}, d:0->{d}, L={L}", paper,
              f"obs_rmse[{a},{d},{L}]", kind="text" if paper == "div." else "rel", tol=SIM, why_tol=SIM_WHY, explain=STEP_NOTE)
        for a, d, L, paper in (
            (0.1, 1, 100, 0.04185), (0.1, 1, 19000, 0.02423), (0.1, 1, 20000, "div."),
            (0.1, 5, 100, 0.21130), (0.1, 5, 19000, 0.11416), (0.1, 5, 20000, "div."),
            (0.5, 1, 100, 0.00876), (0.5, 1, 19000, 0.00450), (0.5, 1, 20000, "div."),
            (1, 1, 100, 0.00439), (1, 1, 19000, 0.00225), (1, 1, 20000, 0.00225),
            (2, 1, 100, 0.00220), (2, 1, 19000, 0.00112), (2, 1, 20000, 0.00112),
        )
    ),
    *(
        Claim(f"tab_observer.failed_a{a}_d{d}_L{L}", "Table tab:observer_regimes", f"task failure (asterisk) at a={a}, d:0->{d}, L={L}", paper,
              f"obs_failed[{a},{d},{L}]", kind="bool")
        for a, d, L, paper in ((0.1, 1, 100, False), (0.1, 1, 19000, False), (0.1, 5, 100, True), (0.1, 5, 19000, True))
    ),
)


def _canonical_claims() -> tuple[Claim, ...]:
    """Table tab:canonical_complete_metrics: 6 cases x 3 controllers x 5 metrics on t in [2, 4) s."""
    table = {
        ("N", "P"): (2.71e-11, 1.82e-10, 3.05e-10, 3.44e-9, 2.31e-8),
        ("N", "O"): (2.74e-11, 1.84e-10, 3.09e-10, 3.48e-9, 2.33e-8),
        ("N", "S"): (1.62e-10, 1.04e-9, 1.67e-9, 1.71e-8, 1.10e-7),
        ("D", "P"): (0.00320, 0.01688, 2.002, 10.21, 183.96),
        ("D", "O"): (0.00318, 0.01680, 2.002, 10.21, 187.27),
        ("D", "S"): (0.00088, 0.00516, 2.000, 18.01, 579.34),
        ("G", "P"): (2.74e-11, 1.84e-10, 3.09e-9, 3.48e-8, 2.33e-7),
        ("G", "O"): (6.20e-6, 2.64e-5, 9.68e-4, 0.00981, 0.03564),
        ("G", "S"): (5.02e-15, 1.38e-14, 6.44e-12, 5.22e-11, 8.47e-10),
        ("LG", "P"): (0.00320, 0.01688, 20.021, 102.12, 1839.6),
        ("LG", "O"): (0.03180, 0.10975, 20.246, 44.61, 203.17),
        ("LG", "S"): (0.00992, 0.04462, 20.072, 65.46, 894.12),
        ("MG", "P"): (0.00320, 0.01688, 4.004, 20.42, 367.92),
        ("MG", "O"): (0.00636, 0.03067, 4.009, 15.29, 195.93),
        ("MG", "S"): (0.00178, 0.00982, 4.002, 27.10, 696.68),
        ("HG", "P"): (0.00320, 0.01688, 1.001, 5.11, 91.98),
        ("HG", "O"): (0.00159, 0.00897, 1.000, 6.86, 171.30),
        ("HG", "S"): (0.00045, 0.00272, 1.000, 11.53, 420.74),
    }
    metrics = ("rmse_e1", "max_abs_e1", "rms_x2", "rms_u", "max_abs_u")
    names = {"P": "expert", "O": "observer", "S": "student"}
    out = []
    for (case, ctrl), values in table.items():
        tiny = case in ("N", "G")  # round-off-level residuals: only their order of magnitude is meaningful
        for metric, value in zip(metrics, values):
            out.append(Claim(
                f"tab_canonical.{case}.{ctrl}.{metric}", "Table tab:canonical_complete_metrics",
                f"{case} / {ctrl}: {metric} on t in [2, 4) s", value, f"canonical[{case},{names[ctrl]},{metric}]",
                kind="abs" if tiny else "rel", tol=1e-6 if tiny else SIM,
                why_tol=("floating-point residual of an exactly settled loop: anything below 1e-6 is the same zero"
                         if tiny else SIM_WHY),
                explain=STUDENT_NOTE if ctrl == "S" else STEP_NOTE, learned=(ctrl == "S")))
    return tuple(out)


def _section7_claims() -> tuple[Claim, ...]:
    return (
        *(Claim(f"canonical.reduction_{case}", "Sec. 7.3", f"student reduces RMSE vs tuned observer in {case}", paper,
                f"canonical_reduction[{case}]", tol=0.10, why_tol="'approximately'; learned student",
                explain=STUDENT_NOTE + "; ours is {canonical_reduction[" + case + "]:.2f}", learned=True)
          for case, paper in (("LG", 0.69), ("MG", 0.72), ("HG", 0.72))),
        *(Claim(f"canonical.x2_equilibrium_{case}", "Sec. 7.3", f"RMS(x2) near d/a in {case}", paper,
                f"canonical[{case},expert,rms_x2]", tol=0.01, why_tol="'near': 1% of the equilibrium d/a")
          for case, paper in (("LG", 20.0), ("MG", 4.0), ("HG", 1.0))),
        # Table tab:ablation
        *(Claim(f"ablation.nrmse.{m}", "Table tab:ablation", f"offline action NRMSE, {label}", paper, f"ablation_nrmse[{m}]",
                tol=0.5, why_tol="shape only: the paper's dataset is unreleased", explain=STUDENT_NOTE, learned=True)
          for m, label, paper in (("static_direct", "static direct action", 0.3960), ("history_direct", "history direct action", 0.3451),
                                  ("uniform", "structured, uniform alpha", 0.2053), ("action_derived", "structured, action-derived", 0.1746),
                                  ("task_weighted", "structured, task-weighted", 0.1611))),
        Claim("ablation.direct_fail", "Table tab:ablation", "both direct-action policies fail every closed-loop trial (4/4)", True,
              "ablation_direct_all_fail", kind="bool", explain=STUDENT_NOTE, learned=True),
        Claim("ablation.structured_stable", "Table tab:ablation", "structured students remain stable with no failure", True,
              "ablation_structured_no_fail", kind="bool", explain=STUDENT_NOTE, learned=True),
        # 25-case grid
        Claim("grid.mean_expert", "Sec. 7.5", "grid mean post-transition RMSE, expert", 0.00751, "grid_mean[expert]", tol=SIM, why_tol=SIM_WHY,
              explain="the grid passes through the paper's 'original rate limiters' whose slopes are not printed; ours uses the documented rates"),
        Claim("grid.mean_student", "Sec. 7.5", "grid mean post-transition RMSE, student", 0.00889, "grid_mean[student]", tol=0.25,
              why_tol="learned student", explain=STUDENT_NOTE, learned=True),
        Claim("grid.mean_observer", "Sec. 7.5", "grid mean post-transition RMSE, observer L=19000", 0.02888, "grid_mean[observer]", tol=SIM, why_tol=SIM_WHY,
              explain="the grid passes through the paper's 'original rate limiters' whose slopes are not printed; ours uses the documented rates"),
        Claim("grid.student_wins", "Sec. 7.5", "student outperforms the observer in 22 of 25 cases", 22, "grid_student_wins", kind="abs", tol=3,
              why_tol="learned student: within 3 cases", explain=STUDENT_NOTE, learned=True),
        Claim("grid.student_no_failure", "Sec. 7.5", "the student has no task failure on the grid", True, "grid_student_no_failure", kind="bool",
              explain=STUDENT_NOTE, learned=True),
        Claim("grid.observer_failures", "Sec. 7.5", "the observer fails exactly at (0.1, 6) and (0.1, 8)", "(0.1,6) (0.1,8)",
              "grid_observer_failures", kind="text", explain="see grid.mean_observer"),
        # hard transition
        *(Claim(f"hard.{ctrl}", "Sec. 7.5", f"hard transition (0.5,5)->(0.1,8) RMSE, {ctrl}", paper, f"hard[{ctrl}]",
                tol=0.25 if ctrl == "student" else SIM, why_tol="learned student" if ctrl == "student" else SIM_WHY,
                explain=STUDENT_NOTE if ctrl == "student" else "rate limiters of the transition are not printed", learned=(ctrl == "student"))
          for ctrl, paper in (("expert", 0.01745), ("student", 0.01821), ("observer", 0.15741))),
        # observer gain scan
        Claim("gainscan.mean_L1000", "Sec. 7.6", "mean observer RMSE over four seeds at L=1000", 0.04548, "gainscan_mean[1000]", tol=SIM, why_tol=SIM_WHY,
              explain="the four 'unseen tuning seeds' are the paper's random regime sequences, which are not printed; ours are certify's seeds 0-3"),
        Claim("gainscan.mean_L19000", "Sec. 7.6", "mean observer RMSE over four seeds at L=19000", 0.04153, "gainscan_mean[19000]", tol=SIM, why_tol=SIM_WHY,
              explain="the four 'unseen tuning seeds' are the paper's random regime sequences, which are not printed; ours are certify's seeds 0-3"),
        Claim("gainscan.improvement_15000_19000", "Sec. 7.6", "improvement of mean RMSE from L=15000 to 19000", 5.9e-5, "gainscan_improvement", tol=0.5,
              why_tol="a difference of two nearby means: only its order of magnitude is robust", explain="seeds not printed (see gainscan.mean_L1000)"),
        Claim("gainscan.diverge_from_20000", "Sec. 7.6", "all four runs diverge at L=20000 and every higher tested gain", True, "gainscan_diverge_from_20000", kind="bool"),
        # 60-s trials
        *(Claim(f"trials60.mean_{ctrl}", "Sec. 7.7", f"eight 60-s trials: mean RMSE, {ctrl}", paper, f"trials60_mean[{ctrl}]",
                tol=0.25 if ctrl == "student" else 0.15, why_tol="random regime sequences of the paper's seeds are not printed: same distribution, other draws",
                explain=("the paper's eight seeds' regime sequences are not printed; ours are certify's seeds; " + (STUDENT_NOTE if ctrl == "student" else "")),
                learned=(ctrl == "student"))
          for ctrl, paper in (("expert", 0.00720), ("student", 0.00802), ("observer", 0.02587))),
        *(Claim(f"trials60.rms_u_{ctrl}", "Sec. 7.7", f"eight 60-s trials: control RMS, {ctrl}", paper, f"trials60_rms_u[{ctrl}]",
                tol=0.25, why_tol="random regime sequences of the paper's seeds are not printed",
                explain="the paper's eight seeds' regime sequences are not printed; ours are certify's seeds", learned=(ctrl == "student"))
          for ctrl, paper in (("expert", 80.30), ("student", 76.54), ("observer", 45.00))),
        Claim("trials60.reduction", "Abstract, Sec. 7.7", "student reduces RMSE by about 69% relative to the tuned observer", 0.69,
              "trials60_reduction", tol=0.10, why_tol="'about'", explain=STUDENT_NOTE, learned=True),
        Claim("trials60.no_divergence", "Sec. 7.7", "no controller diverges in the eight 60-s trials", True, "trials60_no_divergence", kind="bool"),
        Claim("trials60.student_within_1.2x", "issue aim (Sec. 7.7)", "student 60-s mean RMSE within 1.2x of the expert", 1.2, "trials60_student_over_expert",
              kind="le", tol=1.2, why_tol="issue aim", explain=STUDENT_NOTE, learned=True),
        # noise boundary
        Claim("noise.no_failure_1e-4", "Sec. 7.7", "student: no task failure for sigma_x1 <= 1e-4", True, "noise_no_failure_le_1e-4", kind="bool",
              explain=STUDENT_NOTE, learned=True),
        Claim("noise.fails_1e-3", "Sec. 7.7", "student saturates and fails the difficult case at sigma_x1 = 1e-3", True, "noise_fails_1e-3", kind="bool",
              explain=STUDENT_NOTE, learned=True),
    )


CLAIMS = CLAIMS + _canonical_claims() + _section7_claims()

_ids = [c.id for c in CLAIMS]
if len(_ids) != len(set(_ids)):  # pragma: no cover - a registry bug, caught at import
    raise RuntimeError("duplicate claim ids: " + ", ".join(sorted({i for i in _ids if _ids.count(i) > 1})))
