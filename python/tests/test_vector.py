"""thor.make_vec against N single envs: same observations, rewards, flags and autoreset (same-step and
next-step); the output buffers with copy=False (reused) and copy=True (new arrays); the GIL setting."""

import gc

import numpy as np
import pytest

import thor


@pytest.mark.parametrize("env_id, threads, copy", [("CartPole-v1", 1, True), ("CartPole-v1", 1, False),
                                                   ("Acrobot-v1", 2, True), ("InvertedPendulum-v4", 1, False)])
def test_make_vec_equals_single_envs(env_id, threads, copy):
    n, seed = 5, 11
    venv = thor.make_vec(env_id, n, threads=threads, seed=seed, horizon=30, copy=copy, autoreset_mode="SameStep")
    singles = [thor.make(env_id, horizon=30) for _ in range(n)]
    obs, _ = venv.reset()
    single_obs = [e.reset(seed=seed + i)[0] for i, e in enumerate(singles)]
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
                assert info["_final_obs"][i] and info["_final_info"][i]
                np.testing.assert_array_equal(info["final_obs"][i], o)
                o, _ = e.reset()
            elif "final_obs" in info:
                assert info["final_obs"][i] is None and not info["_final_obs"][i]
            np.testing.assert_array_equal(obs[i], o)
    assert ended > 0


@pytest.mark.parametrize("threads", [1, 2])
def test_next_step_autoreset_equals_single_envs(threads):
    """The step that ends a copy returns its last observation; the next one resets it (its action
    unused), with reward 0 and both flags False."""
    n = 4
    venv = thor.make_vec("CartPole-v1", n, threads=threads, horizon=12)
    assert venv.metadata["autoreset_mode"] == thor.AutoresetMode.NEXT_STEP
    singles = [thor.make("CartPole-v1", horizon=12) for _ in range(n)]
    obs, _ = venv.reset(seed=3)
    np.testing.assert_array_equal(obs, np.stack([e.reset(seed=3 + i)[0] for i, e in enumerate(singles)]))
    rng = np.random.default_rng(0)
    pending = np.zeros(n, bool)
    resets = 0
    for _ in range(60):
        actions = rng.integers(2, size=n)
        obs, rewards, terminated, truncated, info = venv.step(actions)
        assert "final_obs" not in info
        for i, e in enumerate(singles):
            if pending[i]:
                o, r, term, trunc = e.reset()[0], 0.0, False, False
                resets += 1
            else:
                o, r, term, trunc, _ = e.step(actions[i])
            assert (r, term, trunc) == (rewards[i], terminated[i], truncated[i])
            np.testing.assert_array_equal(obs[i], o)
            pending[i] = term or trunc
    assert resets >= n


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


def run_lockstep(venv, steps, seed=0):
    """Every step's outputs, copied, for random actions; and the arrays step returned (not copied).
    With same-step autoreset the fifth output is the first copy's final_obs row on steps where it ended."""
    rng = np.random.default_rng(seed)
    obs, _ = venv.reset()
    kept, returned = [(obs.copy(),)], [(obs,)]
    for _ in range(steps):
        obs, rewards, terminated, truncated, info = venv.step(rng.integers(2, size=venv.num_envs))
        ended = np.flatnonzero(info["_final_obs"]) if "final_obs" in info else []
        final = info["final_obs"][ended[0]] if len(ended) else None
        outputs = (obs, rewards, terminated, truncated, final, info.get("_final_obs"))
        kept.append(tuple(None if x is None else x.copy() for x in outputs))
        returned.append(outputs)
    return kept, returned


def test_copy_false_reuses_the_buffers_and_copy_true_does_not():
    n, steps = 4, 60
    reused = thor.make_vec("CartPole-v1", n, seed=3, copy=False, autoreset_mode="SameStep")
    fresh = thor.make_vec("CartPole-v1", n, seed=3, copy=True, autoreset_mode="SameStep")
    assert (reused.copy, fresh.copy) == (False, True)
    kept_r, returned_r = run_lockstep(reused, steps)
    kept_f, returned_f = run_lockstep(fresh, steps)
    # the same values either way, step by step (final_obs too, on the steps where a copy ended)
    ended_steps = 0
    for a, b in zip(kept_r, kept_f):
        for x, y in zip(a, b):
            assert (x is None) == (y is None)
            if x is not None:
                np.testing.assert_array_equal(x, y)
                assert x.dtype == y.dtype
        ended_steps += len(a) > 1 and a[4] is not None
    assert ended_steps >= 2
    # copy=False: every step returns the same arrays (reset's observations too), holding the last step
    obs_buffers = {id(r[0]) for r in returned_r}
    assert len(obs_buffers) == 1
    for k in range(1, 4):
        assert len({id(r[k]) for r in returned_r[1:]}) == 1
    # the final_obs rows are views of one buffer
    final = [r[4] for r in returned_r[1:] if r[4] is not None]
    assert len(final) >= 2 and len({id(x.base) for x in final}) == 1 and final[0].base is not None
    np.testing.assert_array_equal(returned_r[1][0], kept_r[-1][0])  # overwritten by the later steps
    np.testing.assert_array_equal(returned_r[1][1], kept_r[-1][1])
    # copy=True: new arrays each step, which later steps leave alone
    assert len({id(r[0]) for r in returned_f}) == len(returned_f)
    for r, k in zip(returned_f, kept_f):
        for x, y in zip(r, k):
            if x is not None:
                np.testing.assert_array_equal(x, y)


def test_release_gil_settings_give_the_same_steps():
    outputs = []
    for release_gil in (None, True, False):
        venv = thor.make_vec("CartPole-v1", 3, seed=5, release_gil=release_gil, autoreset_mode="SameStep")
        kept, _ = run_lockstep(venv, 40)
        if release_gil is not None:
            assert venv._core.released_gil is release_gil
        outputs.append(kept)
    for other in outputs[1:]:
        for a, b in zip(outputs[0], other):
            for x, y in zip(a, b):
                if x is not None:
                    np.testing.assert_array_equal(x, y)


def test_the_bound_step_keeps_its_env_alive():
    venv = thor.make_vec("CartPole-v1", 2, seed=0)
    venv.reset()
    step = venv.step
    assert step.__name__ == "step"
    del venv
    gc.collect()
    obs, rewards, terminated, truncated, info = step(np.zeros(2, np.int64))
    assert obs.shape == (2, 4) and rewards.tolist() == [1.0, 1.0]


def test_actions_of_other_integer_types_and_layouts():
    """The int64 fast path and the general path read the same actions."""
    a = thor.make_vec("CartPole-v1", 4, seed=1)
    b = thor.make_vec("CartPole-v1", 4, seed=1)
    a.reset()
    b.reset()
    actions = np.array([[1, 0], [0, 1], [1, 1], [0, 0]], np.int64)
    for t in range(2):
        column = actions[:, t]  # not C-contiguous
        assert not column.flags.c_contiguous
        oa = a.step(column)[0]
        ob = b.step(column.astype(np.int32))[0]
        np.testing.assert_array_equal(oa, ob)
    with pytest.raises(ValueError, match="action -1 of copy 2 is not in the action space"):
        a.step(np.array([0, 1, -1, 0], np.int64))
