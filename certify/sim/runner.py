"""Run a named scenario with named controllers and turn the batch into rows
(one per case and controller, the keys of ``certify simulate --json``).

The two scenarios that are procedures on the deployed loop an audit config declares (the
falsification of the regional certificate, the student with and without its clip) combine the
simulator with certificates: they are use-cases, in :mod:`certify.application.falsification`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from certify.errors import ParameterError
from certify.sim.controllers import Expert, Observer, Student
from certify.sim.engine import BatchResult, Controller, PlantConfig, simulate
from certify.sim.estimators import OracleEstimator
from certify.sim.scenarios import Scenario

CONTROLLER_NAMES = ("expert", "observer", "student")


def parse_controllers(text: str | Sequence[str]) -> tuple:
    names = [n.strip() for n in (text.split(",") if isinstance(text, str) else text) if n.strip()]
    if not names:
        raise ParameterError(f"--controllers is empty; valid: {', '.join(CONTROLLER_NAMES)}")
    for n in names:
        if n not in CONTROLLER_NAMES:
            raise ParameterError(f"--controllers: unknown controller {n!r:.40}; valid: {', '.join(CONTROLLER_NAMES)}")
    return tuple(dict.fromkeys(names))


def build_controllers(names: Sequence[str], scenario: Scenario, estimator=None) -> list[Controller]:
    """Controller objects for the names; "observer" expands to the scenario's gains."""
    out: list[Controller] = []
    for n in names:
        if n == "expert":
            out.append(Expert())
        elif n == "observer":
            out.extend(Observer(L) for L in scenario.observer_gains)
        else:
            out.append(Student(estimator if estimator is not None else OracleEstimator()))
    return out


@dataclass(frozen=True, eq=False)
class ScenarioRun:
    scenario: Scenario
    result: BatchResult
    rows: tuple


def rows_of(result: BatchResult) -> list[dict]:
    rows = []
    for b, metrics in enumerate(result.metrics):
        case = result.cases[result.case_of[b]]
        ctrl = result.controllers[result.controller_of[b]]
        row = {"case": case.name, "controller": ctrl.label}
        row.update(case.params)
        if isinstance(ctrl, Observer):
            row["L"] = ctrl.L
        row["window"] = list(case.window)
        row.update(metrics.as_dict())
        rows.append(row)
    return rows


def run_scenario(
    scenario: Scenario,
    controller_names=None,
    *,
    estimator=None,
    config: PlantConfig = PlantConfig(),
    record: bool = False,
    record_every: int = 1,
    progress: bool = False,
) -> ScenarioRun:
    names = parse_controllers(controller_names) if controller_names is not None else scenario.default_controllers
    controllers = build_controllers(names, scenario, estimator)
    result = simulate(scenario.cases, controllers, config, record=record, record_every=record_every, progress=progress)
    return ScenarioRun(scenario, result, tuple(rows_of(result)))
