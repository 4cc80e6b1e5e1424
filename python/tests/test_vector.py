"""thor.make_vec against N single envs: same observations, rewards, flags and same-step autoreset."""

import numpy as np
import pytest

import thor


@pytest.mark.parametrize("env_id, threads", [("CartPole-v1", 1), ("Acrobot-v1", 2), ("InvertedPendulum-v4", 1)])
def test_make_vec_equals_single_envs(env_id, threads):
    n, seed = 5, 11
    venv = thor.make_vec(env_id, n, threads=threads, seed=seed, horizon=30)
    singles = [thor.make(env_id, horizon=30) for _ in range(n)]
    obs, _ = venv.reset()
    single_obs = [e.reset(seed=thor.derive_seed(seed, i))[0] for i, e in enumerate(singles)]
    np.testing.assert_array_equal(obs, np.stack(single_obs))
    assert obs.dtype == single_obs[0].dtype
    rng = np.random.default_rng(0)
    space = venv.single_action_space
    ended = 0
    for _ in range(80):
        if hasattr(space, "n"):
            actions = rng.integers(space.n, size=n)
        else:
            actions = rng.uniform(space.low, space.high, size=(n,) + space.shape)
        obs, rewards, terminated, truncated, info = venv.step(actions)
        for i, e in enumerate(singles):
            o, r, term, trunc, _ = e.step(actions[i] if hasattr(space, "n") else actions[i])
            assert (r, term, trunc) == (rewards[i], terminated[i], truncated[i])
            if term or trunc:  # same-step autoreset: the last observation is in info
                ended += 1
                assert info["_final_obs"][i]
                np.testing.assert_array_equal(info["final_obs"][i], o)
                o, _ = e.reset()
            np.testing.assert_array_equal(obs[i], o)
    assert ended > 0


def test_make_vec_bad_actions():
    venv = thor.make_vec("CartPole-v1", 3, seed=0)
    with pytest.raises(ValueError, match="call reset"):
        venv.step(np.zeros(3, np.int64))
    venv.reset()
    with pytest.raises(ValueError, match=r"must have shape \(3,\)"):
        venv.step(np.zeros(4, np.int64))
    with pytest.raises(TypeError, match="must be integers"):
        venv.step(np.zeros(3))
    with pytest.raises(ValueError, match="action 2 of copy 1 is not in the action space Discrete"):
        venv.step(np.array([0, 2, 0]))
    with pytest.raises(ValueError, match="num_envs must be in"):
        thor.make_vec("CartPole-v1", 0)
