"""The Gymnasium path of thor (python/thor/gymnasium_env.py): gymnasium.Env subclasses with
gymnasium.spaces, the thor/<id> registration, gymnasium.make and gymnasium.make_vec.

With the real Gymnasium importable (its source on PYTHONPATH), these tests run against it in this
process. Without it, test_the_gymnasium_path_under_the_stand_in runs them (and those of
test_gymnasium_vector.py) in a child process whose PYTHONPATH puts a STAND-IN first:
python/tests/gymnasium_stand_in/gymnasium, a minimal module written from the facts of Gymnasium's source
(see its README), so that `import thor` finds it.
"""

import importlib.util
import os
import subprocess
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
STAND_IN = os.path.join(HERE, "gymnasium_stand_in")
CHILD = os.environ.get("THOR_GYMNASIUM_STAND_IN") == "1"
REAL_GYMNASIUM = not CHILD and importlib.util.find_spec("gymnasium") is not None
GYMNASIUM_FILES = [__file__, os.path.join(HERE, "test_gymnasium_vector.py")]
under_gymnasium = pytest.mark.skipif(not (CHILD or REAL_GYMNASIUM),
                                     reason="Gymnasium is not importable: runs in the child process with the stand-in")
under_stand_in = under_gymnasium  # the tests below run under the real Gymnasium or, without it, the stand-in


def test_the_gymnasium_path_under_the_stand_in():
    if CHILD or REAL_GYMNASIUM:
        pytest.skip("the real Gymnasium is importable: this file's tests ran against it" if REAL_GYMNASIUM
                    else "the parent's test")
    env = dict(os.environ, THOR_GYMNASIUM_STAND_IN="1",
               PYTHONPATH=os.pathsep.join([STAND_IN, os.environ.get("PYTHONPATH", "")]))
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rs", *GYMNASIUM_FILES],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    assert " passed" in r.stdout and " failed" not in r.stdout, r.stdout


@under_stand_in
def test_thor_sees_gymnasium():
    import gymnasium

    import thor
    assert getattr(gymnasium, "STAND_IN", False) == CHILD and thor.GYMNASIUM
    assert issubclass(thor.ThorEnv, gymnasium.Env)
    assert issubclass(thor.ThorVectorEnv, gymnasium.vector.VectorEnv)


@under_stand_in
def test_spaces_are_gymnasium_spaces():
    from gymnasium import spaces

    import thor
    env = thor.make("Acrobot-v1")
    assert isinstance(env.observation_space, spaces.Box)
    assert env.observation_space.shape == (6,) and env.observation_space.dtype == np.float32
    assert isinstance(env.action_space, spaces.Discrete) and env.action_space.n == 3
    pendulum = thor.make("InvertedPendulum-v4")
    assert isinstance(pendulum.action_space, spaces.Box) and pendulum.action_space.shape == (1,)
    assert pendulum.action_space.dtype == np.float32
    venv = thor.make_vec("CartPole-v1", 3)
    assert isinstance(venv.observation_space, spaces.Box) and venv.observation_space.shape == (3, 4)
    assert isinstance(venv.action_space, spaces.MultiDiscrete) and venv.action_space.nvec.tolist() == [2, 2, 2]


@under_stand_in
def test_every_task_is_registered_under_thor():
    import gymnasium

    import thor
    for env_id in thor.env_ids():
        spec = gymnasium.registry["thor/" + env_id]
        assert spec.namespace == "thor"
        assert spec.entry_point == "thor.gymnasium_env:ThorEnv"
        assert spec.vector_entry_point == "thor.gymnasium_env:ThorVectorEnv"
        assert spec.kwargs == {"env_id": env_id} and spec.max_episode_steps is None
    thor.gymnasium_env.register_gymnasium_envs()  # a second import registers nothing twice


@under_stand_in
def test_gymnasium_make_steps_as_thor_make():
    import gymnasium

    import thor
    env = gymnasium.make("thor/Acrobot-v1")
    assert isinstance(env.unwrapped, thor.ThorEnv)
    assert type(env).__name__ == "OrderEnforcing" and type(env.env).__name__ == "PassiveEnvChecker"
    assert env.spec.id == "thor/Acrobot-v1" and env.spec.kwargs == {"env_id": "Acrobot-v1"}
    with pytest.raises(gymnasium.error.ResetNeeded, match="before calling env.reset"):
        env.step(0)
    direct = thor.make("Acrobot-v1")
    obs, info = env.reset(seed=7)
    assert isinstance(info, dict)
    # ThorEnv.reset calls gymnasium.Env.reset, which seeds np_random from the seed
    expected = np.random.Generator(np.random.PCG64(np.random.SeedSequence(7)))
    assert env.unwrapped.np_random.random() == expected.random()
    np.testing.assert_array_equal(obs, direct.reset(seed=7)[0])
    rng = np.random.default_rng(0)
    for _ in range(30):
        a = int(rng.integers(3))
        got, want = env.step(a), direct.step(a)
        np.testing.assert_array_equal(got[0], want[0])
        assert got[1:4] == want[1:4]


@under_stand_in
def test_gymnasium_make_with_a_horizon_truncates_there():
    import gymnasium
    env = gymnasium.make("thor/CartPole-v1", horizon=4)
    assert env.unwrapped.horizon == 4
    env.reset(seed=0)
    flags = [env.step(i % 2)[2:4] for i in range(4)]
    assert flags == [(False, False)] * 3 + [(False, True)]


@under_stand_in
def test_gymnasium_make_vec_is_the_cpp_vector_env():
    import gymnasium

    import thor
    venv = gymnasium.make_vec("thor/CartPole-v1", num_envs=4, seed=3, copy=False)
    assert isinstance(venv, thor.ThorVectorEnv) and venv.num_envs == 4 and venv.copy is False
    assert venv.metadata["autoreset_mode"] == thor.AutoresetMode.NEXT_STEP
    assert venv.spec.kwargs["num_envs"] == 4
    for mode in thor.AutoresetMode:  # a keyword of make_vec reaches the vector entry point
        other = gymnasium.make_vec("thor/CartPole-v1", 2, autoreset_mode=mode)
        assert other.metadata["autoreset_mode"] is mode and other.autoreset_mode is mode
        if hasattr(gymnasium.vector, "AutoresetMode"):
            assert isinstance(other.metadata["autoreset_mode"], gymnasium.vector.AutoresetMode)
    direct = thor.make_vec("CartPole-v1", 4, seed=3)
    np.testing.assert_array_equal(venv.reset()[0], direct.reset()[0])
    for t in range(25):
        a = np.array([t % 2, 1, 0, (t // 3) % 2], np.int64)
        for x, y in zip(venv.step(a)[:4], direct.step(a)[:4]):
            np.testing.assert_array_equal(x, y)
    venv.close()


@under_stand_in
def test_a_gymnasium_env_subclass_trains(tmp_path):
    """A user's task written as a gymnasium.Env with gymnasium.spaces, trained by thor.train."""
    import gymnasium
    from gymnasium import spaces

    import thor

    class Walk(gymnasium.Env):
        metadata = {"render_modes": []}

        def __init__(self):
            self.observation_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
            self.action_space = spaces.Discrete(2)
            self.spec = gymnasium.envs.registration.EnvSpec(id="Walk-v0", max_episode_steps=20)
            self._x = 0.0

        def reset(self, *, seed=None, options=None):
            super().reset(seed=seed)
            self._x = float(self.np_random.uniform(-0.5, 0.0))
            return np.array([self._x], np.float32), {}

        def step(self, action):
            self._x = min(1.0, max(-1.0, self._x + (0.1 if int(action) == 1 else -0.1)))
            done = self._x >= 1.0 - 1e-9
            return np.array([self._x], np.float32), float(done), done, False, {}

    r = thor.train(Walk, algo="trpo", iterations=2, timesteps_per_batch=200, num_envs=2, out_dir=tmp_path / "run")
    assert r.config["env"] == "Walk-v0" and r.config["horizon"] == 20
    assert len(r.curve["rollout/ep_reward_mean"]) == 2


@under_gymnasium
@pytest.mark.skipif(CHILD, reason="the stand-in has no env checker: checked against the real Gymnasium")
def test_gymnasiums_env_checker_passes_every_task():
    """Without a warning but the checker's note on infinite Box bounds, which Gymnasium's own MuJoCo
    tasks get as well (their observation spaces are unbounded too), the note on Box action spaces not
    in [-1, 1] (InvertedPendulum's [-3, 3], as Gymnasium's own), and make's note that a v0 has a newer
    version, as Gymnasium's own CartPole-v0 gets."""
    expected = ("infinity. This is probably too", "symmetric and normalized space", "is out of date")
    import warnings

    import gymnasium
    from gymnasium.utils.env_checker import check_env

    import thor
    for env_id in thor.env_ids():
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            check_env(gymnasium.make("thor/" + env_id).unwrapped, skip_render_check=True)
        messages = [str(w.message) for w in caught]
        unexpected = [m for m in messages if not any(e in m for e in expected)]
        assert not unexpected, (env_id, unexpected)


@under_gymnasium
def test_a_users_day_env_demos_minari_oracle_thor(tmp_path):
    """A user's gymnasium.Env registered with gymnasium.register, demonstrations by thor.record_demos,
    a Minari dataset by thor.save_minari (read by minari.load_dataset when Minari is importable), the
    oracle fitted on the dataset directory, and THOR with it."""
    import importlib.util

    import gymnasium
    from gymnasium import spaces

    import thor

    class Corridor(gymnasium.Env):
        metadata = {"render_modes": []}

        def __init__(self):
            self.observation_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
            self.action_space = spaces.Discrete(2)
            self._x = 0.0

        def reset(self, *, seed=None, options=None):
            super().reset(seed=seed)
            self._x = float(self.np_random.uniform(-0.2, 0.0))
            return np.array([self._x], np.float32), {}

        def step(self, action):
            self._x = min(1.0, max(-1.0, self._x + (0.1 if int(action) == 1 else -0.1)))
            done = self._x >= 1.0 - 1e-9
            return np.array([self._x], np.float32), float(done), done, False, {}

    if "UserCorridor-v0" not in gymnasium.registry:
        gymnasium.register("UserCorridor-v0", entry_point=Corridor, max_episode_steps=30)
    env = gymnasium.make("UserCorridor-v0")
    demos = thor.record_demos(env, lambda obs: 1, episodes=12, seed=0)
    assert demos["env_id"] == "UserCorridor-v0" and demos["horizon"] == 30 and len(demos["episodes"]) == 12
    data_dir = thor.save_minari(tmp_path / "minari", "user/corridor/expert-v0", demos, env.observation_space,
                                env.action_space)
    if importlib.util.find_spec("minari") is not None:
        os.environ["MINARI_DATASETS_PATH"] = str(tmp_path / "minari")
        import minari
        assert minari.load_dataset("user/corridor/expert-v0").total_episodes == 12
    oracle, report = thor.fit_oracle(os.path.dirname(data_dir), mc_epochs=2, td_epochs=1, max_lookahead=5)
    assert isinstance(oracle, thor.Oracle) and isinstance(report, dict)
    run = thor.train(lambda: gymnasium.make("UserCorridor-v0"), algo="thor", k=3, oracle=oracle, iterations=2,
                     timesteps_per_batch=300, num_envs=2, out_dir=tmp_path / "run")
    assert run.config["env"] == "UserCorridor-v0" and run.config["horizon"] == 30 and run.config["horizon_k"] == 3
    assert len(run.curve["rollout/ep_reward_mean"]) == 2
