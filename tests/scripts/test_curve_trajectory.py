"""scripts/curve_trajectory.py on hand-made runs: means, ranges and peaks computed by hand."""
import pathlib
import subprocess
import sys

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "curve_trajectory.py"


def write_run(runs, name, rewards, finished=True):
    run = runs / name
    run.mkdir(parents=True)
    rows = ["time/iteration,rollout/ep_reward_mean,rollout/ep_len_mean"]
    rows += [f"{i},{r},{100 + 10 * i}" for i, r in enumerate(rewards)]
    (run / "progress.csv").write_text("\n".join(rows) + "\n")
    if finished:
        (run / "summary.json").write_text("{}")


def run_script(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True)


def test_means_ranges_and_peaks_over_finished_seeds_only(tmp_path):
    runs = tmp_path / "runs"
    write_run(runs, "Task__thor__k10__s0", [0.0, 1.0, 0.5])
    write_run(runs, "Task__thor__k10__s1", [0.0, 0.25, 0.75])
    write_run(runs, "Task__thor__k10__s2", [9.0, 9.0, 9.0], finished=False)  # still running: left out
    write_run(runs, "Task__thor__k100__s0", [7.0, 7.0, 7.0])  # another configuration
    out = run_script(tmp_path, "Task__thor__k10", "--columns", "rollout/ep_reward_mean,rollout/ep_len_mean",
                     "--iterations", "1,2")
    assert out.returncode == 0, out.stderr
    assert "Task__thor__k10: 2 seeds (0, 1)" in out.stdout
    assert "| 1 | 0.625 [0.25, 1] | 110 [110, 110] |" in out.stdout
    assert "| 2 | 0.625 [0.5, 0.75] | 120 [120, 120] |" in out.stdout
    assert "seed 0: 1: 1, last 0.5" in out.stdout
    assert "seed 1: 2: 0.75, last 0.75" in out.stdout


def test_bad_input_is_named(tmp_path):
    write_run(tmp_path / "runs", "Task__trpo__kH__s0", [0.0, 1.0])
    missing = run_script(tmp_path, "Task__thor__k10")
    assert missing.returncode != 0 and "no finished runs Task__thor__k10__s*" in missing.stderr
    column = run_script(tmp_path, "Task__trpo__kH", "--columns", "train/kl", "--iterations", "0")
    assert column.returncode != 0 and "column 'train/kl'" in column.stderr
    past = run_script(tmp_path, "Task__trpo__kH", "--iterations", "0,5")
    assert past.returncode != 0 and "iteration 5 is past the runs' 2 iterations" in past.stderr
