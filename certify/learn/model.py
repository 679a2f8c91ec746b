"""A trained model folder: weights plus a JSON sidecar, written atomically.

Layout of ``DIR``::

    weights.npz    W1, b1, W2, b2, W3, b3 (float64, the simulator's z @ W layout)
    model.json     the sidecar: format, kind, inputs, delays, scaler, clip bounds,
                   shapes, weights_sha256, config and config_hash, domain, metrics

Loading checks the sidecar against the weights (every shape, the content hash
of the arrays, the feature count implied by the delays and the scaler length)
and ``model_sha256``, a hash over every field that changes the network's output
(scaler center and halfwidth, clip bounds, delays, kind, weights), and refuses a
mismatch or an unreadable archive with a one-line :class:`ModelError`.  The folder is
built by :func:`certify.atomic.atomic_dir`, so a failed run leaves no partial
model behind.
"""

from __future__ import annotations

import hashlib
import json
import os
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from certify.atomic import atomic_dir
from certify.errors import CertifyError, ModelError
from certify.input_files import open_archive, read_text
from certify.sim.controllers import MLPPolicy
from certify.sim.estimators import MLPEstimator

from .dataset import MAX_SEED
from .domain import Domain
from .network import LOG_ALPHA_BOUNDS, alpha_from_output, mlp_forward
from .scaling import Scaler

FORMAT = "certify.student/1"
COMMAND = "certify train"  #: named in the marker of a model folder
WEIGHTS = "weights.npz"
SIDECAR = "model.json"
ARRAY_NAMES = ("W1", "b1", "W2", "b2", "W3", "b3")
KINDS = ("log-alpha", "action")  #: structured inverse-gain estimator, direct-action policy
INPUTS = ("history", "static")


def weights_digest(arrays: dict) -> str:
    """SHA-256 of the arrays' names, shapes and float64 bytes (independent of zip metadata)."""
    h = hashlib.sha256()
    for name in ARRAY_NAMES:
        arr = np.ascontiguousarray(arrays[name], dtype=np.float64)
        h.update(name.encode())
        h.update(str(arr.shape).encode())
        h.update(arr.tobytes())
    return h.hexdigest()


#: The sidecar fields that change what the network computes; ``model_sha256`` covers all of them.
OUTPUT_FIELDS = ("kind", "inputs", "delays", "scaler", "log_alpha_bounds", "u_center", "u_scale", "weights_sha256")


def model_digest(sidecar: dict) -> str:
    """SHA-256 over every output-affecting sidecar field (the weights enter through weights_sha256)."""
    core = {name: sidecar.get(name) for name in OUTPUT_FIELDS}
    return hashlib.sha256(json.dumps(core, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def config_digest(config: dict) -> str:
    return hashlib.sha256(json.dumps(config, sort_keys=True).encode()).hexdigest()[:16]


@dataclass(frozen=True)
class TrainedModel:
    """Weights, input scaling and their metadata, checked against each other."""

    arrays: dict
    scaler: Scaler
    kind: str = "log-alpha"
    inputs: str = "history"
    delays: tuple[int, ...] = ()
    log_alpha_bounds: tuple[float, float] = LOG_ALPHA_BOUNDS
    u_center: float = 0.0
    u_scale: float = 1.0
    config: dict | None = None
    domain: dict | None = None
    metrics: dict | None = None

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ModelError(f"model kind must be one of {', '.join(KINDS)}, got {self.kind!r}")
        if self.inputs not in INPUTS:
            raise ModelError(f"model inputs must be one of {', '.join(INPUTS)}, got {self.inputs!r}")
        missing = [n for n in ARRAY_NAMES if n not in self.arrays]
        if missing:
            raise ModelError(f"model weights lack {', '.join(missing)}")
        arrays = {n: np.asarray(self.arrays[n], dtype=np.float64) for n in ARRAY_NAMES}
        W1, b1, W2, b2, W3, b3 = (arrays[n] for n in ARRAY_NAMES)
        chain = [
            ("W1", W1.ndim == 2),
            ("b1", b1.shape == (W1.shape[1],)),
            ("W2", W2.ndim == 2 and W2.shape[0] == W1.shape[1]),
            ("b2", b2.shape == (W2.shape[1],)),
            ("W3", W3.ndim == 2 and W3.shape == (W2.shape[1], 1)),
            ("b3", b3.shape == (1,)),
        ]
        for name, ok in chain:
            if not ok:
                raise ModelError(
                    f"model weight {name} has shape {arrays[name].shape}, inconsistent with the layers before it"
                )
        n_in = W1.shape[0]
        if self.scaler.size != n_in:
            raise ModelError(f"scaler has {self.scaler.size} features but W1 expects {n_in}")
        if self.inputs == "history" and self.delays and 3 * len(self.delays) != n_in:
            raise ModelError(f"{len(self.delays)} delays give {3 * len(self.delays)} features but W1 expects {n_in}")
        if self.inputs == "static" and n_in != 3:
            raise ModelError(f"a static-observation model takes 3 inputs (x1, x2, r), W1 expects {n_in}")
        if not all(np.all(np.isfinite(a)) for a in arrays.values()):
            raise ModelError("model weights hold NaN or infinity")
        object.__setattr__(self, "arrays", arrays)

    @property
    def n_inputs(self) -> int:
        return int(self.arrays["W1"].shape[0])

    def output(self, raw: np.ndarray) -> np.ndarray:
        """Network output f on raw (unscaled) inputs, through the deployment scaling."""
        return mlp_forward(self.arrays, self.scaler.transform(raw))

    def alpha(self, raw_features: np.ndarray) -> np.ndarray:
        """(alphaout) alpha_hat on raw history features (structured models only)."""
        if self.kind != "log-alpha":
            raise ModelError("this model is a direct-action policy; it has no inverse-gain output")
        return alpha_from_output(self.output(raw_features))

    def action(self, raw: np.ndarray) -> np.ndarray:
        """u (unsaturated) of a direct-action model."""
        if self.kind != "action":
            raise ModelError("this model is an inverse-gain estimator; use alpha()")
        return self.u_center + self.u_scale * self.output(raw)

    def sidecar(self) -> dict:
        side = {
            "format": FORMAT,
            "kind": self.kind,
            "inputs": self.inputs,
            "delays": list(self.delays),
            "n_inputs": self.n_inputs,
            "shapes": {n: list(self.arrays[n].shape) for n in ARRAY_NAMES},
            "weights_sha256": weights_digest(self.arrays),
            "scaler": self.scaler.as_dict(),
            "log_alpha_bounds": list(self.log_alpha_bounds),
            "alpha_bounds": [float(np.exp(b)) for b in self.log_alpha_bounds],
            "u_center": self.u_center,
            "u_scale": self.u_scale,
            "config": self.config,
            "config_hash": config_digest(self.config or {}),
            "domain": self.domain,
            "metrics": self.metrics,
        }
        side["model_sha256"] = model_digest(side)
        return side

    def save(self, directory: str | os.PathLike, flag: str = "--out", force: bool = False) -> Path:
        """Write ``weights.npz`` and ``model.json`` into ``directory``, atomically (a folder of ``certify train``;
        ``force``: replace a certify folder of another command, see :func:`certify.atomic.atomic_dir`)."""
        with atomic_dir(directory, flag=flag, command=COMMAND, force=force) as tmp:
            np.savez(tmp / WEIGHTS, **self.arrays)
            (tmp / SIDECAR).write_text(json.dumps(self.sidecar(), indent=2, sort_keys=True) + "\n", encoding="utf-8")
        return Path(directory)


def load_model(directory: str | os.PathLike) -> TrainedModel:
    """Load a model folder, refusing any mismatch between sidecar and weights."""
    directory = Path(directory)
    if not directory.is_dir():
        what = "is not a folder" if directory.exists() else "does not exist"
        raise ModelError(f"model folder {directory} {what}")
    side_path, weights_path = directory / SIDECAR, directory / WEIGHTS
    for p in (side_path, weights_path):
        if not os.path.lexists(p) or p.is_dir():  # a FIFO or device of that name is refused when it is read
            raise ModelError(f"model folder {directory} lacks {p.name}")
    try:
        side = json.loads(read_text(side_path, "model sidecar", ModelError))
    except (json.JSONDecodeError, RecursionError) as exc:
        raise ModelError(
            f"{side_path} is not valid JSON: {' '.join(str(exc).split()) or 'nested too deeply'}"
        ) from None
    if not isinstance(side, dict) or side.get("format") != FORMAT:
        raise ModelError(
            f"{side_path} has format {side.get('format') if isinstance(side, dict) else None!r}, expected {FORMAT!r}"
        )
    with open_archive(weights_path, "model weights", ModelError) as fh:  # a regular file within the cap
        try:
            npz = np.load(fh, allow_pickle=False)
            if not isinstance(npz, np.lib.npyio.NpzFile):
                raise ValueError("a single .npy array, not an .npz archive")
            with npz:
                arrays = {k: npz[k] for k in npz.files}
        except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error) as exc:
            # a truncated or byte-flipped archive: say so in one line, never as numpy's pickle hint
            reason = "truncated or corrupted archive" if "pickle" in str(exc) else f"{type(exc).__name__}: {exc}"
            raise ModelError(f"{weights_path} is not a readable .npz file ({reason})") from None
    missing = [n for n in ARRAY_NAMES if n not in arrays]
    if missing:
        raise ModelError(f"{weights_path} lacks {', '.join(missing)}")
    shapes = side.get("shapes") or {}
    for name in ARRAY_NAMES:
        if list(arrays[name].shape) != list(shapes.get(name, [])):
            raise ModelError(
                f"{weights_path} {name} has shape {list(arrays[name].shape)} but the sidecar says {shapes.get(name)}"
            )
    if weights_digest(arrays) != side.get("weights_sha256"):
        raise ModelError(
            f"{weights_path} does not match the sidecar's weights_sha256 (weights changed after training?)"
        )
    if "model_sha256" not in side:
        raise ModelError(f"{side_path} has no model_sha256 (written by an older certify): retrain with certify train")
    if model_digest(side) != side["model_sha256"]:
        raise ModelError(
            f"{side_path}: the scaler, clip bounds, delays or kind differ from what model_sha256 covers "
            "(edited after training?)"
        )
    config = side.get("config")
    if config is not None and config_digest(config) != side.get("config_hash"):
        raise ModelError(f"{side_path}: config_hash does not match the stored config")
    _check_unhashed(side, side_path)
    try:
        return TrainedModel(
            arrays=arrays,
            scaler=Scaler.from_dict(side["scaler"]),
            kind=side["kind"],
            inputs=side["inputs"],
            delays=tuple(int(d) for d in side.get("delays", [])),
            log_alpha_bounds=_bound_pair(side["log_alpha_bounds"]),
            u_center=float(side.get("u_center", 0.0)),
            u_scale=float(side.get("u_scale", 1.0)),
            config=config,
            domain=side.get("domain"),
            metrics=side.get("metrics"),
        )
    except (KeyError, TypeError, ValueError) as exc:
        raise ModelError(f"{side_path} is malformed: {exc}") from None


def _bound_pair(value: Any) -> tuple[float, float]:
    lo, hi = (float(b) for b in value)  # ValueError unless exactly two
    return lo, hi


def _check_unhashed(side: dict, side_path: Path) -> None:
    """The sidecar fields model_sha256 does not cover but coverage and evaluation read: the declared
    domain (it sizes the fresh trajectories) and the training seed (fresh seeds are derived from it)."""
    config = side.get("config")
    if config is not None and not isinstance(config, dict):
        raise ModelError(f"{side_path}: config must be an object, got {type(config).__name__}")
    data = (config or {}).get("data")
    if data is not None and not isinstance(data, dict):
        raise ModelError(f"{side_path}: config.data must be an object, got {type(data).__name__}")
    seed = (data or {}).get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
        raise ModelError(f"{side_path}: config.data.seed must be an integer in [0, 2**63 - 1], got {seed!r:.40}")
    if side.get("domain") is not None:
        try:
            Domain.from_dict(side["domain"])
        except CertifyError as exc:
            raise ModelError(f"{side_path}: {exc}") from None


def to_estimator(model: TrainedModel):
    """The simulator's ``MLPEstimator`` (structured) or ``MLPPolicy`` (direct) for a model."""
    common = dict(model.arrays)
    common.update(center=model.scaler.center, halfwidth=model.scaler.halfwidth, clip=model.scaler.clip)
    if model.kind == "log-alpha":
        lo, hi = model.log_alpha_bounds
        return MLPEstimator(**common, log_alpha_lo=lo, log_alpha_hi=hi, name="student")

    return MLPPolicy(**common, inputs=model.inputs, u_center=model.u_center, u_scale=model.u_scale, name="direct")


def load_student(directory: str | os.PathLike):
    """Load ``DIR`` and return the simulator's estimator (``MLPEstimator``) for ``certify simulate --student``."""
    model = load_model(directory)
    if model.kind != "log-alpha":
        raise ModelError(f"{directory} holds a direct-action policy, not a structured student's estimator")
    return to_estimator(model)
