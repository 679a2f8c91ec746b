"""Rollout API for data generation (e.g. privileged-expert datasets for
``certify.learn``): one controller over a list of cases, full arrays back."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from certify.errors import ParameterError
from certify.numbers import finite_float
from certify.sim.cases import Case
from certify.sim.controllers import Controller, Expert
from certify.sim.engine import REC_U, REC_X1, REC_X1M, REC_X2, REC_X2M, PlantConfig, simulate
from certify.sim.features import history_features
from certify.sim.scenarios import random_cases

__all__ = ["Rollout", "rollout", "random_cases", "Case"]


@dataclass(frozen=True, eq=False)
class Rollout:
    """Arrays of shape (n_traj, n_steps); trajectory i is ``cases[i]``.

    Steps after a divergence (or past a shorter case's horizon) are NaN.
    """

    t: np.ndarray
    x1: np.ndarray
    x2: np.ndarray
    x1_meas: np.ndarray
    x2_meas: np.ndarray
    u: np.ndarray
    a: np.ndarray
    d: np.ndarray
    r: np.ndarray
    cases: tuple
    diverged: np.ndarray
    Tc: float

    def features(self) -> np.ndarray:
        """The 27 features of (features) for every trajectory and step (n_traj, n_steps, 27)."""
        return history_features(self.x1_meas, self.x2_meas, self.r, self.Tc)


def rollout(
    cases: Sequence[Case],
    controller: Controller = Expert(),
    *,
    Tc: float = 1e-4,
    k1: float = 10.0,
    k2: float = 100.0,
    u_max: float = 12000.0,
    noise_x1: float | None = None,
    noise_seed: int | None = None,
    progress: bool = False,
) -> Rollout:
    """Simulate ``controller`` on every case (batched) and return full trajectories.

    ``noise_x1`` / ``noise_seed``, when given, override every case's sensor noise
    (sigma_x2 = 10 sigma_x1); trajectory i then uses seed ``noise_seed + i``.
    """
    cases = tuple(cases)
    if noise_x1 is not None:
        sigma = finite_float(noise_x1, "noise_x1")
        if sigma < 0:
            raise ParameterError(f"noise_x1 must be >= 0, got {noise_x1!r}")
        base = 0 if noise_seed is None else noise_seed
        cases = tuple(replace(c, noise_x1=sigma, seed=base + i) for i, c in enumerate(cases))
    config = PlantConfig(Tc=Tc, k1=k1, k2=k2, u_max=u_max)
    res = simulate(cases, [controller], config, record=True, progress=progress)
    t, rec = res.recorded()
    n = rec.shape[1]
    r = np.array([c.r for c in cases])[:, None] * np.ones((1, n))
    return Rollout(
        t=t,
        x1=rec[:, :, REC_X1],
        x2=rec[:, :, REC_X2],
        x1_meas=rec[:, :, REC_X1M],
        x2_meas=rec[:, :, REC_X2M],
        u=rec[:, :, REC_U],
        a=res.a[:, :n],
        d=res.d[:, :n],
        r=r,
        cases=cases,
        diverged=np.array([m.diverged for m in res.metrics]),
        Tc=Tc,
    )
