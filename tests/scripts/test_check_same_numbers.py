"""scripts/check_same_numbers.sh on a real two-iteration run: the same numbers, a changed number, and
--restore giving a run without its checkpoint the rerun's policy.bin only when the numbers agree."""
import os
import pathlib
import shutil
import subprocess

import pytest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "check_same_numbers.sh"


@pytest.fixture(scope="module")
def thor():
    path = os.environ.get("THOR_BIN")
    if not path:
        pytest.fail("THOR_BIN (the thor binary) is not set; ctest sets it")
    return path


@pytest.fixture
def run(tmp_path, thor):
    out = tmp_path / "run"
    subprocess.run([thor, "train", "--env", "CartPole-v1", "--algo", "trpo", "--iters", "2", "--batch", "200",
                    "--hidden", "8,8", "--seed", "3", "--out", str(out), "--quiet"], check=True)
    return out


def check(*args):
    return subprocess.run(["bash", str(SCRIPT), *map(str, args)], capture_output=True, text=True)


def test_restore_gives_back_the_same_policy_and_plain_checks_do_not(run, thor):
    original = (run / "policy.bin").read_bytes()
    (run / "policy.bin").unlink()
    plain = check(thor, run)
    assert plain.returncode == 0, plain.stderr
    assert plain.stdout.startswith(f"same      {run} (")
    assert "2 iterations)" in plain.stdout
    assert not (run / "policy.bin").exists()  # a check alone writes nothing
    restored = check("--restore", thor, run)
    assert restored.returncode == 0, restored.stderr
    assert "2 iterations; policy.bin restored)" in restored.stdout
    assert (run / "policy.bin").read_bytes() == original
    assert sorted(p.name for p in run.iterdir() if ".tmp." in p.name) == []


def test_a_changed_number_is_reported_and_restores_nothing(run, thor, tmp_path):
    (run / "policy.bin").unlink()
    lines = (run / "progress.csv").read_text().splitlines()
    header = lines[0].split(",")
    row = lines[2].split(",")
    column = header.index("rollout/ep_reward_mean")
    row[column] = str(float(row[column]) + 1e-9)  # one number of the second iteration
    lines[2] = ",".join(row)
    (run / "progress.csv").write_text("\n".join(lines) + "\n")
    out = check("--restore", thor, run)
    assert out.returncode == 1
    assert out.stdout.startswith(f"DIFFERENT {run} (")
    assert out.stdout.rstrip().endswith("), nothing restored: first differing row 3")
    assert not (run / "policy.bin").exists()


def test_a_run_that_never_finished_is_refused(run, thor):
    (run / "summary.json").unlink()
    out = check("--restore", thor, run)
    assert out.returncode == 2
    assert "has no summary.json (not a finished run)" in out.stderr


def test_the_wall_time_alone_may_differ(run, thor):
    lines = (run / "progress.csv").read_text().splitlines()
    header = lines[0].split(",")
    column = header.index("time/wall_s")
    for i in (1, 2):
        row = lines[i].split(",")
        row[column] = "12345.6"
        lines[i] = ",".join(row)
    (run / "progress.csv").write_text("\n".join(lines) + "\n")
    out = check(thor, run)
    assert out.returncode == 0, out.stdout + out.stderr
    assert out.stdout.startswith("same")
