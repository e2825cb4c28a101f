"""`octo train-nn`: generate the dataset, train MN by LM, validate it, write weights and report."""

from __future__ import annotations

import json
import pprint
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from firmware_model.allocators.mn import MlpWeights

from ..physics.world import World, ideal_world
from ..sweep.executors import CONNECT_TIMEOUT_S, campaign_executor
from ..vehicle_file import load_vehicle
from .dataset import Dataset, generate, print_progress
from .report import evaluate, outside_box_wrenches
from .train import train

__all__ = ["DEFAULT_REPORT", "DEFAULT_WEIGHTS_MODULE", "TrainOptions", "train_nn"]

DEFAULT_WEIGHTS_MODULE = (
    Path(__file__).resolve().parents[2] / "firmware_model" / "allocators" / "mn_default_weights.py"
)
DEFAULT_REPORT = DEFAULT_WEIGHTS_MODULE.with_name("mn_default_validation.json")
_VALIDATION_FLIGHT_FRAC = 0.15
_VALIDATION_ENVELOPE_EVERY = 7
_OUTSIDE_SAMPLES = 2000


@dataclass(frozen=True)
class TrainOptions:
    """What `octo train-nn` was asked for."""

    vehicle_path: str
    out_dir: Path
    target: str = "mmx"
    flights: int = 40
    envelope: int = 12000
    epochs: int = 500
    tolerance: float = 1e-5
    seed: int = 0
    jobs: int | None = None  # local processes (None: every core); None with `cluster`
    cluster: str | None = None  # a Dask scheduler, tcp://HOST:PORT
    cluster_timeout_s: float = CONNECT_TIMEOUT_S  # how long to try reaching it
    write_default: bool = False
    world: World = field(default_factory=ideal_world)  # where the dataset's flights fly


def validation_mask(dataset: Dataset) -> np.ndarray:
    """Hold out the last 15 % of flights (whole flights) and every 7th envelope sample."""
    flights = int(dataset.provenance["flights"])
    held = max(1, round(flights * _VALIDATION_FLIGHT_FRAC))
    mask = dataset.source >= flights - held
    envelope = np.flatnonzero(dataset.source < 0)
    mask[envelope[::_VALIDATION_ENVELOPE_EVERY]] = True
    return mask


def train_nn(options: TrainOptions) -> dict[str, Any]:
    """Run the whole pipeline; returns the validation report (also written to out_dir)."""
    vehicle = load_vehicle(options.vehicle_path)
    options.out_dir.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    print(
        f"generating: {options.flights} flights in world {options.world.name} + {options.envelope} "
        f"envelope wrenches, target {options.target}, on {options.cluster or 'a local pool'}",
        file=sys.stderr,
    )
    # spawn: torch is loaded here, and a forked copy of its thread pools can hang.
    with campaign_executor(
        options.cluster, options.jobs, "spawn", options.cluster_timeout_s
    ) as executor:
        dataset = generate(
            executor,
            options.vehicle_path,
            options.world,
            options.flights,
            options.envelope,
            options.target,
            options.seed,
            print_progress,
        )
    dataset.save(options.out_dir / "dataset.npz")
    generated = time.perf_counter()
    held_out = validation_mask(dataset)
    print(
        f"training: {int((~held_out).sum())} rows, {int(held_out.sum())} held out", file=sys.stderr
    )

    def show(epoch: int, train_loss: float, val_loss: float) -> None:
        if epoch % 10 == 0:
            print(
                f"  epoch {epoch:4d}  train {train_loss:.3e}  validation {val_loss:.3e}",
                file=sys.stderr,
            )

    result = train(
        dataset, held_out, options.epochs, options.tolerance, seed=options.seed, progress=show
    )
    trained = time.perf_counter()
    weights = MlpWeights.from_dict(result.weights)
    flight_rows = held_out & (dataset.source >= 0)
    report = {
        "held_out_flights": evaluate(weights, dataset.u_d[flight_rows], vehicle),
        "held_out_envelope": evaluate(
            weights, dataset.u_d[held_out & (dataset.source < 0)], vehicle
        ),
        "outside_training_box": evaluate(
            weights, outside_box_wrenches(_OUTSIDE_SAMPLES, options.seed + 1, vehicle), vehicle
        ),
        "training": {
            "world": dataset.provenance["world"],
            "best_epoch": result.best_epoch,
            "stop_reason": result.stop_reason,
            "train_loss": result.train_loss[result.best_epoch],
            "validation_loss": result.val_loss[result.best_epoch],
            "initial_train_loss": result.train_loss[0],
            "generation_s": round(generated - started, 1),
            "training_s": round(trained - generated, 1),
        },
    }
    result.weights["validation"] = report
    (options.out_dir / "mn_weights.json").write_text(json.dumps(result.weights, indent=1))
    (options.out_dir / "validation.json").write_text(json.dumps(report, indent=2))
    if options.write_default:
        write_default_module(result.weights)
        DEFAULT_REPORT.write_text(json.dumps(report, indent=2) + "\n")
    return report


def write_default_module(weights: dict[str, Any]) -> None:
    """The shipped weights as a Python module, so the firmware reads no file at run time."""
    DEFAULT_WEIGHTS_MODULE.write_text(
        '"""Default MN weights, written by `octo train-nn --default`; do not edit by hand."""\n\n'
        "from typing import Any\n\n"
        f"WEIGHTS: dict[str, Any] = {pprint.pformat(weights, width=100, sort_dicts=True)}\n"
    )
