"""thor.make_vec against Gymnasium's SyncVectorEnv of gymnasium.make("thor/<id>") copies, step by step,
in each autoreset mode (observations, rewards, flags and info, with copy=True and copy=False), and
Gymnasium's vector wrappers on it.

Runs under the real Gymnasium when importable, else in the child process of test_gymnasium_path.py with
the stand-in. Gymnasium 1.0 has no autoreset modes: there only the next-step mode is compared.
"""

import os

import numpy as np
import pytest

CHILD = os.environ.get("THOR_GYMNASIUM_STAND_IN") == "1"
gymnasium = pytest.importorskip("gymnasium", reason="Gymnasium is not importable: runs with the stand-in")

import thor  # noqa: E402

HAS_MODES = hasattr(gymnasium.vector, "AutoresetMode")
MODES = list(thor.AutoresetMode) if HAS_MODES else [thor.AutoresetMode.NEXT_STEP]
TASKS = [t for t in ("CartPole-v1", "Acrobot-v1", "Hopper-v5") if t in thor.env_ids()]


def sync_vector_env(env_id, n, horizon, mode, copy):
    fns = [lambda: gymnasium.make("thor/" + env_id, horizon=horizon) for _ in range(n)]
    if HAS_MODES:
        return gymnasium.vector.SyncVectorEnv(fns, copy=copy, autoreset_mode=mode)
    return gymnasium.vector.SyncVectorEnv(fns, copy=copy)


def assert_same(got, want, where):
    """Arrays equal in dtype, shape and values; object arrays element by element; dicts key by key."""
    if isinstance(want, dict):
        assert isinstance(got, dict) and sorted(got) == sorted(want), f"{where}: keys {sorted(got)} vs {sorted(want)}"
        for key in want:
            assert_same(got[key], want[key], f"{where}[{key!r}]")
        return
    got, want = np.asarray(got), np.asarray(want)
    assert got.dtype == want.dtype and got.shape == want.shape, f"{where}: {got.dtype}{got.shape} vs {want.dtype}{want.shape}"
    if want.dtype == object:
        for i, (g, w) in enumerate(zip(got, want)):
            assert (g is None) == (w is None), f"{where}[{i}]: {g} vs {w}"
            if w is not None:
                assert_same(g, w, f"{where}[{i}]")
    else:
        np.testing.assert_array_equal(got, want, err_msg=where)


def random_actions(space, n, rng):
    if hasattr(space, "n"):
        return rng.integers(space.n, size=n)
    return rng.uniform(space.low, space.high, size=(n,) + space.shape).astype(space.dtype)


@pytest.mark.parametrize("mode", MODES, ids=lambda m: m.value)
@pytest.mark.parametrize("copy", [True, False], ids=["copy", "no-copy"])
@pytest.mark.parametrize("env_id", TASKS)
def test_each_autoreset_mode_steps_as_sync_vector_env(env_id, copy, mode):
    n, horizon = 4, 20
    ours = thor.make_vec(env_id, n, horizon=horizon, copy=copy, autoreset_mode=mode)
    theirs = sync_vector_env(env_id, n, horizon, mode, copy)
    assert ours.metadata["autoreset_mode"] == mode
    if HAS_MODES:
        assert theirs.metadata["autoreset_mode"] == ours.metadata["autoreset_mode"]
    assert ours.single_observation_space == theirs.single_observation_space
    assert ours.single_action_space == theirs.single_action_space
    assert ours.observation_space == theirs.observation_space
    assert ours.action_space == theirs.action_space

    seeds = [5, 9, 2, 7]
    for got, want, what in zip(ours.reset(seed=seeds), theirs.reset(seed=seeds), ("obs", "info")):
        assert_same(got, want, f"reset {what}")
    rng = np.random.default_rng(1)
    ended_steps = resets = 0
    for t in range(3 * horizon):
        actions = random_actions(ours.single_action_space, n, rng)
        got, want = ours.step(actions), theirs.step(actions)
        for g, w, what in zip(got, want, ("obs", "rewards", "terminated", "truncated", "info")):
            assert_same(g, w, f"step {t} {what}")
        ended = np.logical_or(want[2], want[3])
        ended_steps += bool(ended.any())
        if mode == thor.AutoresetMode.SAME_STEP and ended.any():
            assert "final_obs" in got[4] and got[4]["_final_info"].tolist() == ended.tolist()
        if mode == thor.AutoresetMode.DISABLED and ended.any():
            # the copies that ended are reset by hand; the others keep their observation
            with pytest.raises(ValueError, match="autoreset_mode is Disabled"):
                ours.step(actions)
            mask = ended.copy()
            reset_seeds = [100 + t + i if mask[i] else None for i in range(n)]
            got = ours.reset(seed=reset_seeds, options={"reset_mask": mask})
            want = theirs.reset(seed=reset_seeds, options={"reset_mask": mask.copy()})
            for g, w, what in zip(got, want, ("obs", "info")):
                assert_same(g, w, f"masked reset after step {t} {what}")
            resets += 1
    assert ended_steps >= 2
    if mode == thor.AutoresetMode.DISABLED:
        assert resets == ended_steps


def test_int_seeds_copy_i_with_seed_plus_i_as_sync_vector_env():
    ours = thor.make_vec("Acrobot-v1", 3)
    theirs = sync_vector_env("Acrobot-v1", 3, None, thor.AutoresetMode.NEXT_STEP, True)
    np.testing.assert_array_equal(ours.reset(seed=40)[0], theirs.reset(seed=40)[0])
    singles = [thor.make("Acrobot-v1").reset(seed=40 + i)[0] for i in range(3)]
    np.testing.assert_array_equal(ours.reset(seed=40)[0], np.stack(singles))


@pytest.mark.skipif(CHILD, reason="the stand-in has no vector wrappers: checked against the real Gymnasium")
def test_gymnasium_vector_wrappers_run_on_make_vec():
    """NormalizeObservation refuses same-step envs on Gymnasium >= 1.1 and takes next-step ones;
    RecordEpisodeStatistics reads the mode from metadata. Both give what they give on SyncVectorEnv."""
    from gymnasium.wrappers import vector as wrappers

    def run(env):
        env = wrappers.RecordEpisodeStatistics(wrappers.NormalizeObservation(env))
        obs, _ = env.reset(seed=3)
        out, episodes = [obs], []
        for t in range(200):
            obs, _, _, _, info = env.step(np.full(4, t % 2))
            out.append(obs)
            if "episode" in info:
                episodes.append(info["episode"]["r"][info["_episode"]].tolist())
        return np.stack(out), episodes

    ours, ours_episodes = run(gymnasium.make_vec("thor/CartPole-v1", 4))
    theirs, theirs_episodes = run(sync_vector_env("CartPole-v1", 4, None, thor.AutoresetMode.NEXT_STEP, True))
    np.testing.assert_allclose(ours, theirs, rtol=1e-6)
    assert ours_episodes == theirs_episodes and len(ours_episodes) > 0
    if HAS_MODES:
        with pytest.raises((ValueError, AssertionError)):  # 1.1-1.3 assert, later versions raise
            wrappers.NormalizeObservation(gymnasium.make_vec("thor/CartPole-v1", 4, autoreset_mode="SameStep"))
