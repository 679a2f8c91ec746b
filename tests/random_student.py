"""A valid student model folder in milliseconds: the paper's 27-64-32-1 structure with random weights, written by
TrainedModel.save as ``certify train`` writes it (for tests that need a loadable model, not a trained one)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def write_random_student(folder: Path) -> Path:
    """Write the model to ``folder`` (created) and return it."""
    from certify.learn.domain import DELAYS, Domain
    from certify.learn.model import TrainedModel
    from certify.learn.scaling import Scaler

    rng = np.random.default_rng(0)
    sizes = [(27, 64), (64, 32), (32, 1)]
    arrays = {}
    for i, (n_in, n_out) in enumerate(sizes, 1):
        arrays[f"W{i}"] = rng.normal(0, 1 / np.sqrt(n_in), (n_in, n_out))
        arrays[f"b{i}"] = np.zeros(n_out)
    TrainedModel(
        arrays=arrays,
        scaler=Scaler.fit(rng.normal(size=(200, 27))),
        delays=DELAYS,
        config={"data": {"seed": 1}},
        domain=Domain().as_dict(),
        metrics={},
    ).save(folder)
    return folder
