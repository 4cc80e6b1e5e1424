"""Registered tasks through the Python API: bit-for-bit against `thor env replay`, spaces, seeding,
state round trip, bad input."""

import csv
import io

import numpy as np
import pytest

import thor

FLOAT32_TASKS = {"CartPole-v1", "CartPole-v0", "MountainCar-v0", "Acrobot-v1", "SR-CartPole"}
STEPS = 60


def random_actions(env, rng, n):
    space = env.action_space
    if hasattr(space, "n"):
        return [int(a) for a in rng.integers(space.n, size=n)]
    return [rng.uniform(space.low, space.high) for _ in range(n)]


def action_text(a):
    return str(a) if isinstance(a, int) else ",".join(repr(float(x)) for x in a)


@pytest.mark.parametrize("env_id", thor.env_ids())
def test_steps_equal_the_cli_replay_bit_for_bit(env_id, thor_cli, tmp_path):
    env = thor.make(env_id)
    obs, _ = env.reset(seed=3)
    state = env.get_state()
    actions = random_actions(env, np.random.default_rng(7), STEPS)
    rows = []
    for a in actions:
        obs, reward, terminated, truncated, _ = env.step(a)
        rows.append((env.get_state(), obs, reward, terminated, truncated))
        if terminated or truncated:
            break
    path = tmp_path / "actions.txt"
    path.write_text("".join(action_text(a) + "\n" for a in actions))
    out = thor_cli("env", "replay", "--env", env_id, "--state", ",".join(repr(float(s)) for s in state),
                   "--actions-file", path).stdout
    table = list(csv.DictReader(io.StringIO(out)))[1:]  # row 0 is the start state
    assert len(table) == len(rows)
    for t, (row, (s, o, r, term, trunc)) in enumerate(zip(table, rows)):
        cli_state = np.array([float(row[f"s{i}"]) for i in range(len(s))])
        cli_obs = np.array([float(row[f"o{i}"]) for i in range(len(o))])
        np.testing.assert_array_equal(s, cli_state, err_msg=f"state at step {t + 1}")
        np.testing.assert_array_equal(o.astype(np.float64), cli_obs, err_msg=f"observation at step {t + 1}")
        assert r == float(row["reward"]), t
        assert (term, trunc) == (row["terminated"] == "1", row["truncated"] == "1"), t


@pytest.mark.parametrize("env_id", thor.env_ids())
def test_spaces_dtypes_and_spec(env_id):
    env = thor.make(env_id)
    obs, info = env.reset(seed=0)
    assert isinstance(info, dict)
    expected = np.float32 if env_id in FLOAT32_TASKS else np.float64
    assert obs.dtype == expected and env.observation_space.dtype == expected
    assert obs.shape == env.observation_space.shape
    if thor.GYMNASIUM:  # a gymnasium EnvSpec without a TimeLimit: the task truncates itself at H
        assert env.spec.max_episode_steps is None and env.spec.kwargs["horizon"] == env.horizon > 0
    else:
        assert env.spec.max_episode_steps == env.horizon > 0
    if hasattr(env.action_space, "n"):
        assert env.action_space.n >= 2
    else:
        assert env.action_space.dtype == np.float32 and env.action_space.low.shape == env.action_space.shape


def test_seeding():
    env = thor.make("Acrobot-v1")
    a, _ = env.reset(seed=5)
    b, _ = env.reset(seed=5)
    c, _ = env.reset(seed=6)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    # reset() without a seed continues the stream: a new start, the same sequence after a reseed
    env.reset(seed=5)
    d, _ = env.reset()
    env.reset(seed=5)
    e, _ = env.reset()
    np.testing.assert_array_equal(d, e)
    assert not np.array_equal(a, d)


def test_horizon_truncates_and_state_round_trips():
    env = thor.make("MountainCar-v0", horizon=3)
    env.reset(seed=1)
    flags = [env.step(1)[2:4] for _ in range(3)]
    assert flags == [(False, False), (False, False), (False, True)]
    env.reset(seed=1)
    s = env.get_state()
    o1 = env.step(2)[0]
    env.set_state(s)
    np.testing.assert_array_equal(env.step(2)[0], o1)


def test_box_actions_accept_float32_and_lists():
    env = thor.make("InvertedPendulum-v4")
    env.reset(seed=0)
    a = env.step(np.array([0.5], np.float32))[0]
    env.reset(seed=0)
    np.testing.assert_array_equal(env.step([0.5])[0], a)


@pytest.mark.parametrize("env_id, action, error, message", [
    ("CartPole-v1", 2, ValueError, "action 2 is not in the action space Discrete(2)"),
    ("CartPole-v1", -1, ValueError, "is not in the action space"),
    ("CartPole-v1", 0.5, TypeError, "must be an integer"),
    ("CartPole-v1", np.array([1, 0]), ValueError, "is one integer, got an array of shape (2,)"),
    ("CartPole-v1", np.array([1.0]), TypeError, "must be an integer, got dtype float64"),
    ("CartPole-v1", "left", TypeError, "must be an integer"),
    ("InvertedPendulum-v4", np.zeros(2), ValueError, "needs shape (1,)"),
    ("InvertedPendulum-v4", np.array(["a"]), TypeError, "must hold real numbers"),
    ("InvertedPendulum-v4", np.array([np.nan]), ValueError, "is not finite"),
])
def test_bad_actions_raise_with_the_message(env_id, action, error, message):
    env = thor.make(env_id)
    env.reset(seed=0)
    with pytest.raises(error, match=None) as e:
        env.step(action)
    assert message in str(e.value)


def test_bad_ids_and_states_raise_value_error():
    with pytest.raises(ValueError, match="unknown env id 'CartPole-v7'"):
        thor.make("CartPole-v7")
    with pytest.raises(ValueError, match="horizon must be > 0"):
        thor.make("CartPole-v1", horizon=0)
    env = thor.make("CartPole-v1")
    with pytest.raises(ValueError, match="call reset"):
        env.step(0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="set_state needs 4 values"):
        env.set_state([0.0, 0.0])
