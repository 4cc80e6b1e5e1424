"""thor.train on a registered task and on pure-Python envs; its settings validated as `thor train`'s."""

import numpy as np
import pytest

import thor
from toy_envs import GoRight


def test_registered_task_curve_and_progress(tmp_path):
    seen = []
    run = thor.train("CartPole-v1", algo="trpo", seed=1, iterations=3, timesteps_per_batch=600,
                     out_dir=tmp_path / "run", progress=seen.append)
    r = run.curve["rollout/ep_reward_mean"]
    assert r.shape == (3,) and np.all(np.isfinite(r))
    assert run.config["horizon_k"] == 500 and run.config["env"] == "CartPole-v1"
    assert [s["time/iteration"] for s in seen] == [0, 1, 2]
    assert [s["rollout/ep_reward_mean"] for s in seen] == list(r)
    assert (tmp_path / "run" / "policy.bin").exists()
    # the same run again gives the same curve (determinism through the bindings)
    again = thor.train("CartPole-v1", algo="trpo", seed=1, iterations=3, timesteps_per_batch=600,
                       out_dir=tmp_path / "again")
    np.testing.assert_array_equal(again.curve["rollout/ep_reward_mean"], r)


def test_python_env_learns_with_trpo(tmp_path):
    run = thor.train(GoRight, algo="trpo", seed=0, iterations=8, timesteps_per_batch=800, num_envs=2,
                     out_dir=tmp_path / "run")
    r = run.curve["rollout/ep_reward_mean"]
    assert r[0] < 0.3 and r[-1] >= 0.9, r
    assert run.config["env"] == "GoRight-v0" and run.config["horizon"] == 40


def test_python_env_with_thor_and_an_oracle_fitted_from_its_demonstrations(tmp_path):
    demos = thor.record_demos(GoRight(), lambda obs: 1, episodes=20, seed=100)
    oracle, report = thor.fit_oracle(demos, discount=0.995)
    assert report["train_accuracy"]["r2"] > 0.5
    run = thor.train(GoRight(), algo="thor", k=5, oracle=oracle, seed=0, iterations=8,
                     timesteps_per_batch=800, out_dir=tmp_path / "run")
    r = run.curve["rollout/ep_reward_mean"]
    assert r[-1] >= 0.8, r
    assert run.config["horizon_k"] == 5


def test_aggrevated_takes_an_oracle_object(tmp_path):
    """algo="aggrevated" (THOR at k = 1) with an Oracle object, not only a file."""
    demos = thor.record_demos(GoRight(), lambda obs: 1, episodes=10, seed=100)
    oracle, _ = thor.fit_oracle(demos, discount=0.995, mc_epochs=2, td_epochs=1, max_lookahead=5)
    run = thor.train(GoRight(), algo="aggrevated", oracle=oracle, seed=0, iterations=1,
                     timesteps_per_batch=200, out_dir=tmp_path / "run")
    assert run.config["algo"] == "aggrevated" and run.config["horizon_k"] == 1
    # the oracle goes beside the config, an object by its label and the task it was fitted for
    assert "oracle" not in run.config
    assert run.oracle == {"object": "thor.fit_oracle on GoRight-v0", "env_id": "GoRight-v0", "discount": 0.995,
                          "horizon": 40}


def test_an_oracle_is_checked_against_a_python_envs_task(tmp_path):
    """A Python env is the task its id names (its spec.id, else its class name), the id thor.record_demos
    records: an oracle fitted for another task, discount or horizon is refused, object or file."""
    demos = thor.record_demos(GoRight(), lambda obs: 1, episodes=3, seed=100)
    oracle, _ = thor.fit_oracle(demos, discount=0.995, mc_epochs=2, td_epochs=1, max_lookahead=5)
    class Renamed(GoRight):
        pass

    renamed = Renamed()
    renamed.spec = None  # then its class names the task
    with pytest.raises(ValueError, match="oracle object 'thor.fit_oracle on GoRight-v0': fitted for task "
                                         "'GoRight-v0', the run is on 'Renamed'"):
        thor.train(renamed, algo="aggrevated", oracle=oracle, horizon=40, iterations=1)
    with pytest.raises(ValueError, match="fitted with discount 0.995, the run uses discount 0.99"):
        thor.train(GoRight(), algo="aggrevated", oracle=oracle, discount=0.99, iterations=1)
    path = str(tmp_path / "oracle.json")
    oracle.save(path)
    with pytest.raises(ValueError, match=f"oracle '{path}': fitted for horizon H = 40, the run has H = 30"):
        thor.train(GoRight(), algo="aggrevated", oracle=path, horizon=30, iterations=1)
    # a file is recorded by its path and checksum, an object read from one by its checksum too
    run = thor.train(GoRight(), algo="aggrevated", oracle=path, iterations=1, timesteps_per_batch=200,
                     out_dir=tmp_path / "file")
    assert run.oracle["file"] == path and len(run.oracle["checksum"]) == 16
    loaded = thor.train(GoRight(), algo="aggrevated", oracle=thor.load_oracle(path), iterations=1,
                        timesteps_per_batch=200, out_dir=tmp_path / "loaded")
    assert loaded.oracle["object"] == f"thor.load_oracle('{path}')"
    assert loaded.oracle["checksum"] == run.oracle["checksum"]
    np.testing.assert_array_equal(loaded.curve["rollout/ep_reward_mean"], run.curve["rollout/ep_reward_mean"])


def test_bad_settings_raise_value_error_with_the_config_message(tmp_path):
    with pytest.raises(ValueError, match="key 'iterations' must be >= 1, got 0"):
        thor.train("CartPole-v1", iterations=0)
    with pytest.raises(ValueError, match="unknown key 'iteratons'"):
        thor.train("CartPole-v1", iteratons=3)
    with pytest.raises(ValueError, match="unknown env id"):
        thor.train("CartPole-v9", iterations=1)
    with pytest.raises(ValueError, match="aggrevated"):
        thor.train("CartPole-v1", algo="aggrevated", iterations=1)
    with pytest.raises(ValueError, match="num_envs = 2 needs a class"):
        thor.train(GoRight(), num_envs=2, iterations=1)
    with pytest.raises(TypeError, match="thor.train: env must be a registered task id"):
        thor.train(object(), iterations=1)

    class NoReset:
        observation_space = action_space = None

        def step(self, action):
            pass

    with pytest.raises(TypeError, match="has no 'reset'"):
        thor.train(NoReset(), iterations=1)


class BrokenObs(GoRight):
    def step(self, action):
        return np.zeros(3), 0.0, False, False, {}


def test_errors_inside_the_loop_reach_python(tmp_path):
    with pytest.raises(ValueError, match="returned an observation of 3 values; the observation space has 1"):
        thor.train(BrokenObs(), algo="trpo", iterations=1, timesteps_per_batch=100, out_dir=tmp_path / "a")

    def stop(stats):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        thor.train("CartPole-v1", algo="trpo", iterations=5, timesteps_per_batch=200, out_dir=tmp_path / "b",
                   progress=stop)


def snapshot(run_dir):
    """Each file's bytes and modification time: equal only when nothing was written."""
    return {p.name: (p.read_bytes(), p.stat().st_mtime_ns) for p in sorted(run_dir.iterdir()) if p.is_file()}


def test_a_finished_run_is_returned_as_it_is_refused_for_other_settings_and_replaced_on_request(tmp_path):
    kw = dict(algo="trpo", seed=1, iterations=2, timesteps_per_batch=300, policy_hidden=[8], critic_hidden=[8])
    first = thor.train("CartPole-v1", out_dir=tmp_path / "run", **kw)
    assert not first.already_finished
    before = snapshot(tmp_path / "run")
    # the same learner settings (threads and the state interval are bookkeeping): returned, not run
    seen = []
    again = thor.train("CartPole-v1", out_dir=tmp_path / "run", progress=seen.append, num_threads=2,
                       state_every=0, **kw)
    assert again.already_finished and seen == []
    np.testing.assert_array_equal(again.curve["rollout/ep_reward_mean"], first.curve["rollout/ep_reward_mean"])
    assert again.wall_s == first.wall_s and again.config["num_threads"] == 1
    assert snapshot(tmp_path / "run") == before
    # other settings: refused, naming each key with both values, and nothing touched
    with pytest.raises(ValueError, match=r"holds a finished run of another config \(key 'max_kl' is 0.01 there, "
                                         r"0.02 here; key 'seed' is 1 there, 2 here\)"):
        thor.train("CartPole-v1", out_dir=tmp_path / "run", **dict(kw, seed=2, max_kl=0.02))
    assert snapshot(tmp_path / "run") == before
    # overwrite=True: run again with the new settings
    replaced = thor.train("CartPole-v1", out_dir=tmp_path / "run", overwrite=True, **dict(kw, max_kl=0.02))
    assert not replaced.already_finished and replaced.config["max_kl"] == 0.02
    assert snapshot(tmp_path / "run") != before


def test_the_default_run_directory_is_kept_too(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    kw = dict(algo="trpo", iterations=1, timesteps_per_batch=100, policy_hidden=[8], critic_hidden=[8])
    first = thor.train("CartPole-v1", **kw)
    assert first.run_dir == "runs/CartPole-v1__trpo__kH__s0"
    assert thor.train("CartPole-v1", **kw).already_finished
    with pytest.raises(ValueError, match="key 'gae_lambda' is 0.97 there, 0.9 here"):
        thor.train("CartPole-v1", gae_lambda=0.9, **kw)


def test_init_policy_warm_start_is_recorded_and_checked(tmp_path):
    import json
    kw = dict(algo="trpo", iterations=2, timesteps_per_batch=400, policy_hidden=[16], critic_hidden=[16])
    thor.train("CartPole-v1", seed=1, out_dir=tmp_path / "trained", **kw)
    start = tmp_path / "trained" / "policy.bin"
    warm = thor.train("CartPole-v1", seed=2, out_dir=tmp_path / "warm", init_policy=start, **kw)
    record = json.loads((tmp_path / "warm" / "config.json").read_text())
    assert record["init_policy"] == str(start) and len(record["init_policy_checksum"]) == 16
    assert not warm.already_finished
    # the same warm start is the same run; a cold one in its directory is another
    assert thor.train("CartPole-v1", seed=2, out_dir=tmp_path / "warm", init_policy=start, **kw).already_finished
    with pytest.raises(ValueError, match="init_policy_checksum"):
        thor.train("CartPole-v1", seed=2, out_dir=tmp_path / "warm", **kw)
    with pytest.raises(ValueError, match=r"its policy is categorical 4-16-2, this run's is categorical 4-8-2"):
        thor.train("CartPole-v1", seed=2, out_dir=tmp_path / "misfit", init_policy=start,
                   **dict(kw, policy_hidden=[8]))
    with pytest.raises(TypeError, match="init_policy"):
        thor.train("CartPole-v1", out_dir=tmp_path / "bad", init_policy=3, **kw)


def test_a_run_directory_in_use_raises_blocking_io_error_and_is_left_alone(tmp_path):
    import fcntl
    import os
    kw = dict(algo="trpo", seed=1, iterations=1, timesteps_per_batch=200, out_dir=tmp_path / "run")
    thor.train("CartPole-v1", **kw)
    before = (tmp_path / "run" / "progress.csv").read_bytes()
    fd = os.open(tmp_path / "run", os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)  # another process's run, as far as thor can tell
        with pytest.raises(BlockingIOError, match="is in use: another process is running in it"):
            thor.train("CartPole-v1", overwrite=True, **kw)
    finally:
        os.close(fd)
    assert (tmp_path / "run" / "progress.csv").read_bytes() == before
    assert thor.train("CartPole-v1", **kw).already_finished
