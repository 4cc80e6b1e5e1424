"""Gymnasium's seeding (OS entropy when unseeded, reproducible when seeded, seed lists), Box actions of
Python envs clipped before the env, NaN and inf from Python envs, a failed C++ check as a Python
exception, two threads on one env handle, and wrong argument types named in the error."""

import os
import subprocess
import sys
import threading

import numpy as np
import pytest

import thor
from thor import spaces
from toy_envs import GoRight, Spec


# seeding

def test_unseeded_first_resets_differ_and_seeded_ones_repeat():
    a, b = thor.make("CartPole-v1"), thor.make("CartPole-v1")
    assert not np.array_equal(a.reset()[0], b.reset()[0])
    np.testing.assert_array_equal(a.reset(seed=3)[0], b.reset(seed=3)[0])
    # after a seeded reset, unseeded ones continue the same stream in both
    np.testing.assert_array_equal(a.reset()[0], b.reset()[0])
    va, vb = thor.make_vec("Acrobot-v1", 3), thor.make_vec("Acrobot-v1", 3)
    assert not np.array_equal(va.reset()[0], vb.reset()[0])
    np.testing.assert_array_equal(va.reset(seed=8)[0], vb.reset(seed=8)[0])
    # make_vec's seed is the first reset's, so that make_vec(..., seed=s).reset() repeats
    np.testing.assert_array_equal(thor.make_vec("Acrobot-v1", 3, seed=8).reset()[0], va.reset(seed=8)[0])


def test_unseeded_starts_differ_across_processes():
    code = ("import thor; print(thor.make('CartPole-v1').reset()[0].tolist(), "
            "thor.make_vec('CartPole-v1', 2).reset()[0].tolist())")
    runs = [subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ),
                           check=True).stdout for _ in range(2)]
    assert runs[0] != runs[1], runs
    seeded = ("import thor; print(thor.make('CartPole-v1').reset(seed=1)[0].tolist(), "
              "thor.make_vec('CartPole-v1', 2).reset(seed=1)[0].tolist())")
    runs = [subprocess.run([sys.executable, "-c", seeded], capture_output=True, text=True, env=dict(os.environ),
                           check=True).stdout for _ in range(2)]
    assert runs[0] == runs[1]


def test_seed_lists_seed_each_copy():
    venv = thor.make_vec("Acrobot-v1", 3)
    obs, _ = venv.reset(seed=[7, 1, 7])
    singles = [thor.make("Acrobot-v1").reset(seed=s)[0] for s in (7, 1, 7)]
    np.testing.assert_array_equal(obs, np.stack(singles))
    # None in a list continues that copy's stream, as env.reset(seed=None) does
    single = thor.make("Acrobot-v1")
    single.reset(seed=1)
    obs, _ = venv.reset(seed=[2, None, 3])
    np.testing.assert_array_equal(obs[1], single.reset()[0])
    np.testing.assert_array_equal(obs[0], thor.make("Acrobot-v1").reset(seed=2)[0])
    with pytest.raises(ValueError, match="length must match num_envs=3"):
        venv.reset(seed=[1, 2])
    with pytest.raises(TypeError, match=r"seed\[1\] must be None, an int"):
        venv.reset(seed=[1, "2", 3])
    with pytest.raises(ValueError, match="seed must be an int in"):
        venv.reset(seed=-1)


def test_reset_mask_resets_only_those_copies():
    venv = thor.make_vec("CartPole-v1", 3, seed=0)
    before, _ = venv.reset()
    before = before.copy()
    after, _ = venv.reset(seed=[None, 50, None], options={"reset_mask": np.array([False, True, False])})
    np.testing.assert_array_equal(after[[0, 2]], before[[0, 2]])
    np.testing.assert_array_equal(after[1], thor.make("CartPole-v1").reset(seed=50)[0])
    with pytest.raises(TypeError, match="must have `dtype=np.bool_`"):
        venv.reset(options={"reset_mask": np.array([0, 1, 0])})
    with pytest.raises(ValueError, match="at least one True"):
        venv.reset(options={"reset_mask": np.zeros(3, bool)})


# Box actions of Python envs

class Recorder:
    """Box(-0.1, 0.1) actions; records what it is given. Reward 0, H = 20."""

    def __init__(self, bad=None, bad_step=3):
        self.observation_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.action_space = spaces.Box(-0.1, 0.1, shape=(2,), dtype=np.float32)
        self.spec = Spec("Recorder-v0", 20)
        self.actions, self.bad, self.bad_step, self.t = [], bad, bad_step, 0

    def reset(self, *, seed=None, options=None):
        self.t = 0
        return np.zeros(2, np.float32), {}

    def step(self, action):
        self.actions.append(np.array(action))
        self.t += 1
        obs, reward = np.zeros(2, np.float32), 0.0
        if self.t == self.bad_step and self.bad == "obs":
            obs[1] = np.nan
        if self.t == self.bad_step and self.bad == "inf_obs":
            obs[0] = -np.inf
        if self.t == self.bad_step and self.bad == "reward":
            reward = np.inf
        if self.t == self.bad_step and self.bad == "nan_reward":
            reward = float("nan")
        return obs, reward, False, False, {}


def test_box_actions_of_python_envs_are_clipped_to_the_space(tmp_path):
    env = Recorder()
    thor.train(env, algo="trpo", iterations=1, timesteps_per_batch=200, out_dir=tmp_path / "run",
               init_log_std=1.0)
    a = np.stack(env.actions)
    assert a.dtype == np.float32 and len(a) >= 200
    assert a.min() >= np.float32(-0.1) and a.max() <= np.float32(0.1)
    # a policy with std e^1 puts most actions outside +-0.1: those arrive at the bounds
    assert np.mean(np.abs(a) == np.float32(0.1)) > 0.5


@pytest.mark.parametrize("bad, match", [("obs", "step 3 of the episode returned an observation whose component 1 is nan"),
                                        ("inf_obs", "component 0 is -inf"),
                                        ("reward", "step 3 of the episode returned the reward inf"),
                                        ("nan_reward", "returned the reward nan")])
def test_non_finite_observations_and_rewards_raise_naming_env_step_and_value(tmp_path, bad, match):
    with pytest.raises(ValueError, match=match) as e:
        thor.train(Recorder(bad=bad), algo="trpo", iterations=1, timesteps_per_batch=100, out_dir=tmp_path / "run")
    assert "Recorder-v0" in str(e.value)


def test_a_non_finite_reset_observation_raises():
    class BadReset(GoRight):
        def reset(self, *, seed=None, options=None):
            return np.array([np.nan], np.float32), {}

    with pytest.raises(ValueError, match=r"GoRight-v0: reset\(\) returned an observation whose component 0 is nan"):
        thor.train(BadReset(), algo="trpo", iterations=1, timesteps_per_batch=100, out_dir=os.devnull + "-unused")


# a failed C++ check

def test_a_failed_cpp_check_is_a_python_exception():
    with pytest.raises(RuntimeError, match=r"internal error in THOR-cpp.*THOR_CHECK failed: a == b \(1 vs 2\)"):
        thor._thor._fail_check_for_test(1, 2)
    thor._thor._fail_check_for_test(3, 3)  # the interpreter goes on


def test_a_failed_check_in_a_worker_thread_is_a_python_exception():
    """A disabled-mode step of a copy that ended is refused before the C++ check; the check itself,
    raised from VectorEnv's worker threads, is exercised by the C++ tests."""
    venv = thor.make_vec("CartPole-v1", 4, threads=2, seed=0, horizon=2, autoreset_mode="Disabled")
    venv.reset()
    venv.step(np.zeros(4, np.int64))
    venv.step(np.zeros(4, np.int64))
    with pytest.raises(ValueError, match="copy 0 ended at the last step and autoreset_mode is Disabled"):
        venv.step(np.zeros(4, np.int64))


# threads

def _step_from_two_threads(step, calls):
    errors = []

    def run():
        try:
            for _ in range(calls):
                step()
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=run) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors


@pytest.mark.parametrize("copy", [True, False])
def test_two_threads_on_one_vector_env_step_as_one_thread_would(copy):
    """With the same action every step, the state after 2 x 1500 steps from two threads is the state
    after 3000 steps from one, whichever thread made which call: every call ran whole under the lock
    (the GIL is released while stepping, so without the lock the two would step the copies at once)."""
    actions = np.ones(8, np.int64)
    reference = thor.make_vec("Acrobot-v1", 8, seed=0, copy=copy)
    reference.reset()
    for _ in range(3000):
        want = reference.step(actions)
    shared = thor.make_vec("Acrobot-v1", 8, seed=0, copy=copy, release_gil=True)
    shared.reset()
    _step_from_two_threads(lambda: shared.step(actions), 1500)
    got = shared.step(actions)
    want = reference.step(actions)
    np.testing.assert_array_equal(got[0], want[0])
    np.testing.assert_array_equal(shared.time_steps, reference.time_steps)


def test_two_threads_on_one_env_step_as_one_thread_would():
    env, reference = thor.make("Acrobot-v1"), thor.make("Acrobot-v1")
    env.reset(seed=0)
    reference.reset(seed=0)
    for _ in range(400):
        reference.step(np.int64(2))
    _step_from_two_threads(lambda: env.step(np.int64(2)), 200)
    np.testing.assert_array_equal(env.step(2)[0], reference.step(2)[0])
    assert env.elapsed_steps == reference.elapsed_steps


# wrong argument types

def test_train_names_an_oracle_tuple():
    demos = thor.record_demos(GoRight(), lambda obs: 1, episodes=3)
    fitted = thor.fit_oracle(demos, mc_epochs=2, td_epochs=1, max_lookahead=5)
    with pytest.raises(TypeError, match=r"thor.train: oracle must be an Oracle.*thor.fit_oracle returns \(Oracle, report\)"):
        thor.train(GoRight(), oracle=fitted, iterations=1)
    with pytest.raises(TypeError, match=r"thor.train: oracle must be an Oracle, an oracle file path .* got int 3"):
        thor.train("CartPole-v1", oracle=3, iterations=1)


@pytest.mark.parametrize("call, match", [
    (lambda: thor.make(3), "thor.make: env_id must be a registered task id"),
    (lambda: thor.make("CartPole-v1", horizon="10"), "thor.make: horizon must be None or an int"),
    (lambda: thor.make_vec("CartPole-v1", "4"), "thor.make_vec: num_envs must be an int, got str '4'"),
    (lambda: thor.make_vec("CartPole-v1", 4, seed=1.5), "thor.make_vec: seed must be None or an int"),
    (lambda: thor.train("CartPole-v1", k="10"), "thor.train: k must be None or an int"),
    (lambda: thor.train("CartPole-v1", seed=None), "thor.train: seed must be an int"),
    (lambda: thor.train("CartPole-v1", progress=3), "thor.train: progress must be None or a callable"),
    (lambda: thor.train(3.5), "thor.train: env must be a registered task id"),
    (lambda: thor.load_oracle(None), "thor.load_oracle: path must be a str or an os.PathLike"),
    (lambda: thor.fit_oracle([1, 2]), "thor.fit_oracle: demos must be a demonstrations dict"),
    (lambda: thor.record_demos(GoRight(), None, 2), "thor.record_demos: policy must be a callable"),
    (lambda: thor.save_minari("/tmp", 5, {}), "thor.save_minari: dataset_id must be a str"),
])
def test_wrong_argument_types_name_the_argument(call, match):
    with pytest.raises(TypeError, match=match):
        call()


def test_bad_autoreset_mode_names_the_accepted_values():
    with pytest.raises(ValueError, match=r"autoreset_mode must be an AutoresetMode or one of \['NextStep', 'SameStep', 'Disabled'\]"):
        thor.make_vec("CartPole-v1", 2, autoreset_mode="sometimes")


# thor.spaces.Box has gymnasium.spaces.Box's constructor

def test_thor_box_takes_gymnasiums_arguments():
    b = spaces.Box(-0.1, 0.1)
    assert b.shape == (1,) and b.dtype == np.float32 and b.low.tolist() == [np.float32(-0.1)]
    b = spaces.Box(-1.0, 2.0, shape=(3,), dtype=np.float64, seed=4)
    assert b.shape == (3,) and b.dtype == np.float64 and b.high.tolist() == [2.0] * 3
    assert b.contains(b.sample()) and b.is_bounded()
    b = spaces.Box(np.zeros(2), np.inf)
    assert b.shape == (2,) and b.bounded_above.tolist() == [False, False] and b.is_bounded("below")
    assert spaces.Box(0.0, 1.0, (2,)) == spaces.Box(np.zeros(2, np.float32), np.ones(2, np.float32))
    with pytest.raises(ValueError, match="low values must be less than or equal to high"):
        spaces.Box(1.0, 0.0)
    with pytest.raises(TypeError, match="shape to be an iterable"):
        spaces.Box(0.0, 1.0, np.float32)
    with pytest.raises(ValueError, match="dtype must be explicitly provided"):
        spaces.Box(0.0, 1.0, dtype=None)
    with pytest.raises(ValueError, match="low.shape and high.shape don't match"):
        spaces.Box(np.zeros(2), np.ones(3))
