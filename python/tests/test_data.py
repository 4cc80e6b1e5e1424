"""Oracles and demonstrations: values against the C++ fit, file and Minari directory round trips (read
back with h5py and json, following Minari's format), bad input."""

import json
import os

import h5py
import numpy as np
import pytest

import thor

FAST_FIT = ["--set", "mc_epochs=2", "--set", "td_epochs=1", "--set", "max_lookahead=5"]
FAST_FIT_SETTINGS = {"mc_epochs": 2, "td_epochs": 1, "max_lookahead": 5}


@pytest.fixture(scope="module")
def cli_artifacts(thor_cli, tmp_path_factory):
    """A small CartPole expert, its demonstrations as a file and as a Minari dataset, and the oracle
    `thor oracle` fits to the dataset."""
    d = tmp_path_factory.mktemp("cli")
    thor_cli("expert", "--env", "CartPole-v1", "--out", d / "expert", "--iterations", 2, "--batch", 500)
    thor_cli("demos", "--expert", d / "expert", "--steps", 800, "--out", d / "demos.h5")
    thor_cli("demos", "--expert", d / "expert", "--steps", 800, "--out", d / "minari",
             "--minari-dataset-id", "thor/cartpole/test-v0")
    thor_cli("oracle", "--demos", d / "minari" / "thor/cartpole/test-v0", "--out", d / "oracle.json", *FAST_FIT)
    return d


def discounted_returns(rewards, gamma):
    g, out = 0.0, np.zeros(len(rewards))
    for t in reversed(range(len(rewards))):
        g = rewards[t] + gamma * g
        out[t] = g
    return out


def test_oracle_values_against_the_cpp_fit(cli_artifacts):
    oracle = thor.load_oracle(cli_artifacts / "oracle.json")
    assert oracle.env_id == "CartPole-v1" and oracle.obs_dim == 4 and oracle.horizon == 500
    demos = thor.load_demos(cli_artifacts / "minari" / "thor/cartpole/test-v0")
    fit = oracle.meta["fit"]
    # the C++ fit's held-out RMSE, recomputed from Python's values on the same episodes
    errors = []
    assert len(fit["holdout_episodes"]) > 0
    for i in fit["holdout_episodes"]:
        ep = demos["episodes"][i]
        T = len(ep["rewards"])
        v = oracle.values(ep["observations"][:T], ep["time_steps"][:T])
        errors.append(v - discounted_returns(ep["rewards"], oracle.discount))
    rmse = float(np.sqrt(np.mean(np.concatenate(errors) ** 2)))
    assert rmse == pytest.approx(fit["holdout_accuracy"]["rmse"], rel=1e-12)
    # the same fit from Python gives the same network, value for value
    mine, report = thor.fit_oracle(demos, discount=oracle.discount, **FAST_FIT_SETTINGS)
    ep = demos["episodes"][0]
    np.testing.assert_array_equal(mine.values(ep["observations"], ep["time_steps"]),
                                  oracle.values(ep["observations"], ep["time_steps"]))
    assert report["holdout_episodes"] == fit["holdout_episodes"]
    # one observation and an int step
    assert oracle.values(ep["observations"][0], 0).shape == (1,)


def test_minari_directory_follows_minaris_format(cli_artifacts):
    data = cli_artifacts / "minari" / "thor/cartpole/test-v0" / "data"
    meta = json.loads((data / "metadata.json").read_text())
    for key in ["dataset_id", "total_episodes", "total_steps", "data_format", "observation_space",
                "action_space", "env_spec", "minari_version"]:
        assert key in meta, key
    assert meta["dataset_id"] == "thor/cartpole/test-v0" and meta["data_format"] == "hdf5"
    obs_space = json.loads(meta["observation_space"])
    assert obs_space["type"] == "Box" and obs_space["dtype"] == "float32" and obs_space["shape"] == [4]
    assert json.loads(meta["action_space"]) == {"type": "Discrete", "dtype": "int64", "start": 0, "n": 2}
    spec = json.loads(meta["env_spec"])
    assert spec["id"] == "thor/CartPole-v1" and spec["max_episode_steps"] == 500
    assert set(spec) >= {"entry_point", "reward_threshold", "nondeterministic", "order_enforce",
                         "disable_env_checker", "kwargs", "additional_wrappers", "vector_entry_point"}
    steps = 0
    with h5py.File(data / "main_data.hdf5", "r") as f:
        assert len([k for k in f if k.startswith("episode_")]) == meta["total_episodes"]
        for i in range(meta["total_episodes"]):  # Minari reads episode_0 .. episode_{N-1}
            ep = f[f"episode_{i}"]
            T = int(ep.attrs["total_steps"])
            assert ep["observations"].shape == (T + 1, 4) and ep["observations"].dtype == np.float32
            assert ep["actions"].shape == (T,) and ep["actions"].dtype == np.int64
            assert ep["rewards"].shape == ep["terminations"].shape == ep["truncations"].shape == (T,)
            assert ep["terminations"].dtype == bool
            steps += T
    assert steps == meta["total_steps"]
    # the file and the dataset hold the same demonstrations
    a = thor.load_demos(cli_artifacts / "demos.h5")
    b = thor.load_demos(cli_artifacts / "minari" / "thor/cartpole/test-v0")
    assert a["env_id"] == b["env_id"] and len(a["episodes"]) == len(b["episodes"])
    for x, y in zip(a["episodes"], b["episodes"]):
        np.testing.assert_array_equal(x["observations"], y["observations"])
        np.testing.assert_array_equal(x["actions"], y["actions"])


def minari_local_namespaces(root):
    """Minari's list_local_namespaces (minari/namespace.py), restated: the directories under the root
    that hold a namespace_metadata.json, without descending into a dataset (a directory with data/)."""
    out = []

    def walk(ns):
        for name in sorted(os.listdir(os.path.join(root, ns))):
            path = os.path.join(root, ns, name)
            if not os.path.isdir(path) or name.startswith("."):
                continue
            contents = os.listdir(path)
            if "namespace_metadata.json" in contents:
                out.append(os.path.join(ns, name))
            if "data" not in contents:
                walk(os.path.join(ns, name))

    walk("")
    return sorted(out)


def minari_local_datasets(root):
    """Minari's list_local_datasets (minari/storage/local.py), restated: the directories with a data/
    directory, each with its metadata.json, whose dataset_id must equal the directory's path."""
    found = {}

    def walk(ns):
        path = os.path.join(root, ns)
        if os.path.isdir(os.path.join(path, "data")):
            meta = json.loads(open(os.path.join(path, "data", "metadata.json")).read())
            assert meta["dataset_id"] == ns, (meta["dataset_id"], ns)
            found[ns] = meta
            return
        for name in sorted(os.listdir(path)):
            if os.path.isdir(os.path.join(path, name)) and not name.startswith("."):
                walk(os.path.join(ns, name) if ns else name)

    walk("")
    return found


def test_minari_namespaces_list_the_cli_dataset(cli_artifacts):
    root = cli_artifacts / "minari"
    assert minari_local_namespaces(root) == ["thor", "thor/cartpole"]
    for ns in ["thor", "thor/cartpole"]:  # {} as Minari's create_namespace writes it without metadata
        assert json.loads((root / ns / "namespace_metadata.json").read_text()) == {}
    assert not (root / "thor/cartpole/test-v0" / "namespace_metadata.json").exists()
    datasets = minari_local_datasets(root)
    assert list(datasets) == ["thor/cartpole/test-v0"]
    assert datasets["thor/cartpole/test-v0"]["total_episodes"] >= 1


def test_save_minari_keeps_a_namespaces_metadata(tmp_path):
    from toy_envs import GoRight
    env = GoRight()
    demos = thor.record_demos(env, lambda obs: 1, episodes=2, seed=0)
    root = tmp_path / "root"
    thor.save_minari(root, "toy/go-right-v0", demos, env.observation_space, env.action_space)
    (root / "toy" / "namespace_metadata.json").write_text(json.dumps({"description": "toys", "author": "me"}))
    thor.save_minari(root, "toy/walk/go-right-v1", demos, env.observation_space, env.action_space)
    thor.save_minari(root, "flat-v0", demos, env.observation_space, env.action_space)
    assert minari_local_namespaces(root) == ["toy", "toy/walk"]
    assert json.loads((root / "toy" / "namespace_metadata.json").read_text()) == {"description": "toys", "author": "me"}
    assert json.loads((root / "toy/walk" / "namespace_metadata.json").read_text()) == {}
    assert sorted(minari_local_datasets(root)) == ["flat-v0", "toy/go-right-v0", "toy/walk/go-right-v1"]
    with pytest.raises(ValueError, match="is malformed"):  # Minari parses the version as an integer
        thor.save_minari(root, "toy/go-right", demos, env.observation_space, env.action_space)


def test_demos_round_trip_through_file_and_minari(tmp_path):
    from toy_envs import GoRight
    env = GoRight()
    demos = thor.record_demos(env, lambda obs: 1, episodes=3, seed=4)
    thor.save_demos(tmp_path / "d.h5", demos)
    back = thor.load_demos(tmp_path / "d.h5")
    assert back["env_id"] == "GoRight-v0" and back["horizon"] == 40 and back["action_n"] == 2
    data = thor.save_minari(tmp_path / "root", "toy/go-right-v0", demos, env.observation_space, env.action_space)
    assert data == os.fspath(tmp_path / "root" / "toy/go-right-v0" / "data")
    again = thor.load_demos(data)
    assert again["env_id"] == "GoRight-v0" and again["horizon"] == 40
    for x, y, z in zip(demos["episodes"], back["episodes"], again["episodes"]):
        np.testing.assert_array_equal(x["observations"], y["observations"])
        np.testing.assert_array_equal(x["observations"].astype(np.float32), z["observations"])
        np.testing.assert_array_equal(x["actions"], z["actions"])
        np.testing.assert_array_equal(x["rewards"], z["rewards"])
        np.testing.assert_array_equal(x["terminations"], z["terminations"])


def test_a_minari_written_file_without_task_attributes(tmp_path):
    """A main_data.hdf5 as Minari itself writes it (h5py, no root attributes, no time_steps), with its
    metadata.json, reads; the same file alone is refused, naming the missing attribute."""
    data = tmp_path / "CartPole" / "random-v0" / "data"
    data.mkdir(parents=True)
    rng = np.random.default_rng(0)
    with h5py.File(data / "main_data.hdf5", "w") as f:
        for i, T in enumerate([5, 3]):
            g = f.create_group(f"episode_{i}")
            g.attrs["id"] = i
            g.attrs["total_steps"] = T
            g.attrs["seed"] = i
            g.create_dataset("observations", data=rng.normal(size=(T + 1, 4)).astype(np.float32))
            g.create_dataset("actions", data=rng.integers(2, size=T))
            g.create_dataset("rewards", data=np.ones(T))
            g.create_dataset("terminations", data=np.arange(T) == T - 1)
            g.create_dataset("truncations", data=np.zeros(T, bool))
            g.create_group("infos")
    box = {"type": "Box", "dtype": "float32", "shape": [4], "low": [-np.inf] * 4, "high": [np.inf] * 4}
    meta = {"dataset_id": "CartPole/random-v0", "total_episodes": 2, "total_steps": 8, "data_format": "hdf5",
            "minari_version": "0.5.3", "observation_space": json.dumps(box),
            "action_space": json.dumps({"type": "Discrete", "dtype": "int64", "start": 0, "n": 2}),
            "env_spec": json.dumps({"id": "CartPole-v1", "max_episode_steps": 500, "kwargs": {}})}
    (data / "metadata.json").write_text(json.dumps(meta))
    demos = thor.load_demos(tmp_path / "CartPole" / "random-v0")
    assert demos["env_id"] == "CartPole-v1" and demos["horizon"] == 500
    assert [len(e["rewards"]) for e in demos["episodes"]] == [5, 3]
    assert list(demos["episodes"][1]["time_steps"]) == [0, 1, 2, 3]
    with pytest.raises(ValueError, match="missing attribute 'env_id'"):
        thor.load_demos(data / "main_data.hdf5")


def test_bad_data_input_raises():
    with pytest.raises(ValueError, match="cannot read the file"):
        thor.load_demos("/no/such/file.h5")
    with pytest.raises(ValueError, match="cannot read|cannot open|No such"):
        thor.load_oracle("/no/such/oracle.json")
    with pytest.raises(ValueError, match="integer actions need action_n"):
        thor.save_demos("/tmp/never.h5", {"env_id": "X", "horizon": 3, "episodes": [
            {"observations": np.zeros((2, 1)), "actions": np.zeros(1, np.int64), "rewards": np.zeros(1),
             "terminations": np.ones(1, bool), "truncations": np.zeros(1, bool)}]})
    with pytest.raises(ValueError, match="is malformed"):
        thor.save_minari("/tmp", "bad id", {"env_id": "X", "horizon": 3, "action_n": 2, "episodes": [
            {"observations": np.zeros((2, 1)), "actions": np.zeros(1, np.int64), "rewards": np.zeros(1),
             "terminations": np.ones(1, bool), "truncations": np.zeros(1, bool)}]})
    with pytest.raises(ValueError, match="unknown key 'hiden'"):
        thor.fit_oracle({"env_id": "X", "horizon": 3, "action_n": 2, "episodes": [
            {"observations": np.zeros((2, 1)), "actions": np.zeros(1, np.int64), "rewards": np.zeros(1),
             "terminations": np.ones(1, bool), "truncations": np.zeros(1, bool)}]}, hiden=3)
