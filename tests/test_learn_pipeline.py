"""End to end on tiny data: dataset split hygiene and schema, train --fast, coverage; bad input."""

import json
import subprocess
import sys

import numpy as np
import pytest
from random_student import write_random_student

from certify.cli.app import main
from certify.errors import DataError
from certify.learn.dataset import DatasetConfig, generate, load
from certify.learn.domain import Domain
from certify.learn.labels import action_derived_alpha

TINY = DatasetConfig(
    n_trajectories=6,
    fractions=(0.5, 0.25, 0.25),
    stride=25,
    chunk=6,
    domain=Domain(duration=1.5, a_period=0.75, d_period=0.5),
)


@pytest.fixture(scope="module")
def tiny():
    return generate(TINY, show=False)


def test_split_hygiene(tiny):
    cols = tiny.columns
    # each trajectory has exactly one split; every split holds whole trajectories
    per_traj = {t: set(tiny.sample_split()[cols["traj"] == t]) for t in np.unique(cols["traj"])}
    assert all(len(s) == 1 for s in per_traj.values())
    from certify.learn.dataset import split_counts

    counts = tuple(int(c) for c in np.bincount(tiny.traj_split, minlength=3))
    assert counts == split_counts(6, TINY.fractions) and min(counts) >= 1
    # histories never reach before their trajectory's start: every stored sample has k > max delay
    assert cols["k"].min() > max(TINY.domain.delays)
    # the privileged columns are not among the inputs
    a_col = cols["a"][:, None]
    assert not np.any(np.all(np.isclose(cols["features"], a_col), axis=0))


def test_features_of_a_sample_are_its_own_trajectory_history(tiny):
    # rebuild one sample's delay-1000 x2 tap from a fresh run of the same case: it must come from the same trajectory
    from certify.learn.dataset import domain_cases, simulate

    cases = domain_cases(TINY.domain, TINY.n_trajectories, TINY.seed)
    j = 4
    roll = simulate(cases[j : j + 1], TINY.domain)
    m = tiny.columns["traj"] == j
    k = tiny.columns["k"][m]
    i1000 = TINY.domain.delays.index(1000)
    np.testing.assert_array_equal(tiny.columns["features"][m][:, 3 * i1000 + 1], roll.x2_meas[0, k - 1000])


def test_labels_on_simulated_expert_data_are_inverse_gain(tiny):
    c = tiny.columns
    alpha, valid = action_derived_alpha(c["u"], c["q"], c["dx2"], 100.0, saturated=c["saturated"])
    assert valid.mean() > 0.3  # transients keep a good share of samples above q_min
    # float64 roundoff in dx1 = (x1_k - x1_{k-1})/Tc is ~1e-12; / |q| >= 1e-3 gives <= ~1e-8
    assert np.max(np.abs(alpha[valid] * c["a"][valid] - 1)) < 1e-6


def test_dataset_round_trip_and_schema_errors(tiny, tmp_path):
    path = tiny.save(tmp_path / "d.npz")
    back = load(path)
    for k, v in tiny.columns.items():
        np.testing.assert_array_equal(back.columns[k], v)

    def broken(edit, name):
        data = dict(np.load(path))
        edit(data)
        out = tmp_path / name
        np.savez(out, **data)
        return out

    cases = [
        (lambda d: d.pop("q"), "missing.npz", "lacks column"),
        (lambda d: d.__setitem__("u", np.where(np.arange(len(d["u"])) == 3, np.nan, d["u"])), "nan.npz", "NaN"),
        (
            lambda d: d.__setitem__("traj_split", np.where(d["traj_split"] == 2, 0, d["traj_split"])),
            "empty.npz",
            "split test is empty",
        ),
        (lambda d: d.__setitem__("features", d["features"][:, :26]), "shape.npz", "features"),
    ]
    for edit, name, match in cases:
        with pytest.raises(DataError, match=match):
            load(broken(edit, name))
    with pytest.raises(DataError, match="does not exist"):
        load(tmp_path / "none.npz")


def run_cli(*argv):
    return subprocess.run([sys.executable, "-m", "certify", *argv], capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def fast_model(tmp_path_factory):
    out = tmp_path_factory.mktemp("m") / "student"
    proc = run_cli("train", "--fast", "--out", str(out), "--json")
    assert proc.returncode == 0, proc.stderr
    return out, json.loads(proc.stdout)


@pytest.mark.slow  # slow: `certify train --fast` then `certify coverage` in subprocesses (about 18 s)
def test_train_fast_then_coverage(fast_model):
    out, metrics = fast_model
    assert (out / "weights.npz").is_file() and (out / "model.json").is_file()
    assert metrics["n_trajectories"]["test"] >= 1 and metrics["best_epoch"] >= 1
    # the fast config runs one expert-relabelling round on the student's own trajectories
    (round_,) = metrics["selection"]["aggregation"]
    assert round_["round"] == 1 and round_["added_samples"] > 0
    proc = run_cli("coverage", str(out), "--trajectories", "2", "--json", "--min-coverage", "0")
    assert proc.returncode == 0, proc.stderr
    res = json.loads(proc.stdout)
    assert res["rho_interval"] == ["1/10", "4"]
    assert 0 <= res["coverage"] <= 1 and res["n_valid"] > 0
    assert res["n_inside"] == round(res["coverage"] * res["n_valid"])
    assert isinstance(res["leaving"], list)
    # a degenerate interval around 1 that nobody's rho stays inside: every trajectory is listed
    proc = run_cli("coverage", str(out), "--trajectories", "2", "--json", "--rho", "0.9999", "1.0001")
    res = json.loads(proc.stdout)
    assert proc.returncode == 1 and len(res["leaving"]) == 2


@pytest.mark.slow  # slow: certify coverage of a model over a dataset file in a subprocess (about 8 s)
def test_coverage_on_a_dataset_file(fast_model, tiny, tmp_path):
    from certify.learn.coverage import measure_coverage
    from certify.learn.model import load_model

    out, _ = fast_model
    path = tiny.save(tmp_path / "d.npz")
    res = measure_coverage(out, dataset=path, show=False)
    model = load_model(out)
    rho = tiny.columns["a"] * model.alpha(tiny.columns["features"])
    assert res.n_valid == tiny.n_samples
    assert res.n_inside == int(np.sum((rho >= 0.1) & (rho <= 4)))


@pytest.mark.parametrize(
    "argv,match",
    [
        (["coverage", "/nonexistent/model"], "does not exist"),
        (["coverage", "MODEL", "--rho", "4", "0.1"], "lower < upper"),
        (["coverage", "MODEL", "--dataset", "/nonexistent.npz"], "does not exist"),
        (["train", "--fast", "--variant", "bogus"], "--variant"),
        (["train", "--fast", "--epochs", "0"], "--epochs"),
    ],
)
def test_bad_input_is_one_line_exit_2(tmp_path, capsys, argv, match):
    out = write_random_student(tmp_path / "student")  # a valid model folder: each bad input is the only defect
    argv = [str(out) if a == "MODEL" else a for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and match in err[0]


def test_train_into_unwritable_place_leaves_nothing(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["train", "--fast", "--out", str(blocker / "m")]) == 2
    assert "--out" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_coverage_counts_interval_ends_as_inside():
    from certify.learn.coverage import _Tally

    tally = _Tally(0.1, 4.0, 12000.0)
    rho = np.array([0.1, 4.0, np.nextafter(0.1, 0), np.nextafter(4.0, 5), 1.0])
    u = np.array([0.0, 0.0, 0.0, 0.0, 12000.0])
    tally.add(7, "case", np.arange(5) * 1e-4, rho, u, np.zeros(5))
    assert (tally.n_valid, tally.n_inside) == (5, 3)
    assert tally.leaving == [
        {
            "trajectory": 7,
            "case": "case",
            "n_outside": 2,
            "first_t": 2e-4,
            "rho_min": float(rho.min()),
            "rho_max": float(rho.max()),
        }
    ]
    assert tally.saturating[0]["n_recorded_action"] == 1 and tally.saturating[0]["first_t"] == 4e-4


def test_log_uniform_domain_draws_stay_in_range_and_favour_low_gains():
    from certify.learn.dataset import domain_cases

    lo, hi = 0.1, 0.9
    dom = Domain(a_range=(lo, hi), a_distribution="log-uniform", a_period=0.5, duration=60.0)
    t = np.arange(0.25, 60.0, 0.5)  # mid-segment times: the rate limiter has settled on the draw
    a = np.concatenate([c.a.sample(t) for c in domain_cases(dom, 20, 3)])
    assert a.min() >= lo and a.max() <= hi
    # log-uniform: P(a < 0.3) = log 3 / log 9 = 0.5 exactly; uniform would give 0.25.
    # 2400 draws: the binomial std of the fraction is 0.01, so 0.05 is a 5-sigma band
    assert abs(np.mean(a < 0.3) - 0.5) < 0.05
    with pytest.raises(Exception, match="a_distribution"):
        Domain(a_distribution="normal")


def test_saturation_bounded_divergence_is_detected(monkeypatch):
    # alpha = 1000 makes rho = a alpha >= 100: the loop is unstable but held at the actuator
    # limit, so the state never crosses the simulator's divergence bound (diverged_at = -1,
    # which the old `diverged_at >= 0` rule missed); metrics.diverged flags it
    from certify.learn import dataset as ds
    from certify.sim.controllers import Student
    from certify.sim.engine import PlantConfig, simulate
    from certify.sim.estimators import ConstantEstimator

    bad = Student(ConstantEstimator(1000.0))
    cases = ds.domain_cases(TINY.domain, 2, 5)
    assert np.all(simulate(cases, [bad], PlantConfig()).diverged_at < 0)
    roll = ds.simulate(cases, TINY.domain, bad)
    assert roll.diverged.all()
    real = ds.simulate
    monkeypatch.setattr(ds, "simulate", lambda cases, domain, controller=None: real(cases, domain, bad))
    with pytest.raises(DataError, match="diverged"):
        ds.generate(TINY, show=False)


def test_expert_relabelling_reproduces_the_expert_on_its_own_states():
    # on the expert's own rollout the counterfactual expert action at each visited state is
    # the applied one: checks the law, the held (a_k, d_k) and the sample indexing together
    from certify.learn import dataset as ds

    roll = ds.simulate(ds.domain_cases(TINY.domain, 2, 11), TINY.domain)
    plain = ds.rollout_samples(roll, TINY.domain, stride=7)
    relabelled = ds.expert_relabelled_samples(roll, TINY.domain, stride=7)
    np.testing.assert_array_equal(relabelled["k"], plain["k"])
    ok = ~plain["saturated"]
    # same float64 expression evaluated twice (engine vs numpy): equal up to roundoff of |u| <= 12000
    np.testing.assert_allclose(relabelled["u"][ok], plain["u"][ok], rtol=1e-9, atol=1e-7)
    assert np.array_equal(relabelled["saturated"], plain["saturated"])


def test_omega_validation_suite_lies_in_omega_and_avoids_the_test_seeds():
    from certify.learn.ablation import ABLATION_SEEDS
    from certify.learn.evaluation import omega_validation_cases
    from certify.sim.scenarios import TRIAL_SEEDS, TUNING_SEEDS

    cases = omega_validation_cases()
    groups = [g for g, _ in cases]
    assert groups.count("trans") == 24 and groups.count("drop") == 8 and groups.count("long") == 4
    dom = Domain()
    for group, case in cases:
        if group == "long":
            # the random trials must not reuse a Section 7 or ablation seed
            assert case.params["seed"] not in set(TRIAL_SEEDS) | set(TUNING_SEEDS) | set(ABLATION_SEEDS)
            continue
        p = case.params
        for key in ("a", "a_start"):
            assert dom.a_range[0] <= p[key] <= dom.a_range[1]
        for key in ("d", "d_start"):
            assert dom.d_range[0] <= p[key] <= dom.d_range[1]
        if group == "drop":
            assert p["a"] <= 0.15 and p["a_start"] >= 0.3 and p["d"] >= 5


def test_domain_round_trip_and_older_declarations_mean_uniform_a():
    dom = Domain(a_distribution="log-uniform", a_rate=float("inf"))
    assert Domain.from_dict(dom.as_dict()) == dom
    old = dom.as_dict()
    del old["a_distribution"]  # a sidecar written before a_distribution existed
    assert Domain.from_dict(old).a_distribution == "uniform"
