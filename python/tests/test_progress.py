"""thor.read_progress: the library's reader of a run's progress.csv, column by column."""

import csv
import math

import numpy as np

import thor


def test_read_progress_gives_every_column_in_file_order(tmp_path):
    path = tmp_path / "progress.csv"
    path.write_text("time/iteration,rollout/ep_reward_mean,train/kl\n0,1.5,nan\n1,-2.25,1e-300\n")
    curve = thor.read_progress(path)
    assert list(curve) == ["time/iteration", "rollout/ep_reward_mean", "train/kl"]
    np.testing.assert_array_equal(curve["rollout/ep_reward_mean"], [1.5, -2.25])
    assert curve["time/iteration"].dtype == np.float64
    assert math.isnan(curve["train/kl"][0]) and curve["train/kl"][1] == 1e-300


def test_read_progress_matches_the_csv_module_on_a_run(tmp_path):
    run = thor.train("CartPole-v1", algo="trpo", out_dir=tmp_path / "run", iterations=2, timesteps_per_batch=200)
    with open(run.run_dir + "/progress.csv", newline="") as f:
        rows = list(csv.reader(f))
    for i, key in enumerate(rows[0]):
        np.testing.assert_array_equal(run.curve[key], [float(r[i]) for r in rows[1:]])


def test_read_progress_of_an_empty_file_is_empty(tmp_path):
    path = tmp_path / "progress.csv"
    path.write_text("")
    assert thor.read_progress(path) == {}
