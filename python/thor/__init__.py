"""THOR-cpp for Python: Truncated Horizon Policy Search (Sun, Bagnell, Boots, ICLR 2018).

    env = thor.make("Acrobot-v1")                    # Gymnasium's reset/step/spaces
    venv = thor.make_vec("CartPole-v1", 64)          # copies stepped in C++, next-step autoreset
    run = thor.train("CartPole-v1", algo="trpo", iterations=5, timesteps_per_batch=2000)
    run.curve["rollout/ep_reward_mean"]              # the progress.csv columns as NumPy arrays

thor.train takes the settings of `thor train` (PolicySearchConfig's keys, validated the same way) and
any Python env with Gymnasium's API as well as a registered id. Bad input raises ValueError or
TypeError naming the argument; a failed internal check of the C++ library (a bug) raises RuntimeError
instead of aborting the interpreter.
"""

import os

import numpy as np

from . import _thor
from .gymnasium_env import GYMNASIUM, AutoresetMode, ThorEnv, ThorVectorEnv, register_gymnasium_envs

__all__ = ["make", "make_vec", "train", "TrainResult", "load_oracle", "fit_oracle", "Oracle", "load_demos",
           "save_demos", "save_minari", "record_demos", "env_ids", "derive_seed", "ThorEnv", "ThorVectorEnv",
           "AutoresetMode", "GYMNASIUM"]

Oracle = _thor.Oracle
derive_seed = _thor.derive_seed


def env_ids():
    """Ids of the registered tasks."""
    return list(_thor.env_ids())


def _type_name(x):
    return type(x).__name__


def _require(ok, function, argument, accepts, value):
    if not ok:
        raise TypeError(f"{function}: {argument} must be {accepts}, got {_type_name(value)} {value!r:.200}")


def _is_int(x):
    return isinstance(x, (int, np.integer)) and not isinstance(x, bool)


def _is_path(x):
    return isinstance(x, (str, os.PathLike))


def make(env_id, horizon=None):
    """A registered task with Gymnasium's API; `horizon` overrides its time limit H."""
    _require(isinstance(env_id, str), "thor.make", "env_id", "a registered task id (str, see thor.env_ids())",
             env_id)
    _require(horizon is None or _is_int(horizon), "thor.make", "horizon", "None or an int", horizon)
    return ThorEnv(env_id, horizon)


def make_vec(env_id, num_envs, threads=1, seed=None, horizon=None, copy=True, release_gil=None,
             autoreset_mode=AutoresetMode.NEXT_STEP):
    """`num_envs` copies of a registered task stepped together in C++ over `threads` threads, with the
    API of Gymnasium's SyncVectorEnv (see ThorVectorEnv).

    autoreset_mode: AutoresetMode.NEXT_STEP (the default), SAME_STEP or DISABLED, or its value
    ("NextStep", "SameStep", "Disabled"). seed: the seed of the first reset() without one (else OS
    entropy). copy=False returns the same preallocated arrays from every step, overwritten by the next
    one (the fast mode); copy=True, the default, returns new arrays."""
    _require(isinstance(env_id, str), "thor.make_vec", "env_id", "a registered task id (str)", env_id)
    _require(_is_int(num_envs), "thor.make_vec", "num_envs", "an int", num_envs)
    _require(_is_int(threads), "thor.make_vec", "threads", "an int", threads)
    _require(seed is None or _is_int(seed), "thor.make_vec", "seed", "None or an int", seed)
    _require(horizon is None or _is_int(horizon), "thor.make_vec", "horizon", "None or an int", horizon)
    _require(isinstance(copy, (bool, np.bool_)), "thor.make_vec", "copy", "True or False", copy)
    return ThorVectorEnv(env_id, num_envs, threads, seed, horizon, copy, release_gil, autoreset_mode)


class TrainResult:
    """A finished run: run_dir, the resolved config (dict), curve (progress.csv column -> array) and
    the oracle that shaped it (None, or a dict: "file" or "object" (its label), "checksum" when known,
    and the env_id, discount and horizon it was fitted for)."""

    def __init__(self, run_dir, config, curve, diverged, wall_s, already_finished=False, oracle=None):
        self.run_dir = run_dir
        self.config = config
        self.oracle = oracle
        self.curve = curve
        self.diverged = diverged
        self.wall_s = wall_s
        self.already_finished = already_finished  # out_dir held this finished run; nothing was run

    def __repr__(self):
        r = self.curve.get("rollout/ep_reward_mean", np.array([]))
        return (f"TrainResult({self.run_dir!r}, {len(r)} iterations, final ep_reward_mean "
                f"{r[-1] if len(r) else float('nan'):.4g})")


def read_progress(path):
    """A progress.csv as {column: float64 array} (read by the library's one reader of it)."""
    return _thor.read_progress(os.fspath(path))


def train(env, algo="thor", k=None, oracle=None, seed=0, out_dir=None, progress=None, overwrite=False,
          init_policy=None, **settings):
    """Policy search: THOR (k, oracle), AggreVaTeD (algo="aggrevated") or TRPO-GAE (algo="trpo").

    env: a registered id, a thor.make env, a Python env with Gymnasium's API (one copy), or a class /
    function making such envs (num_envs copies). oracle: an Oracle, an oracle file, or None (V^e = 0);
    either is checked against the run: fitted for its task (a Python env's spec.id, else its class
    name, as thor.record_demos records it; or settings' env), discount and horizon.
    settings: any key of `thor train`'s config (iterations, timesteps_per_batch, horizon, discount,
    policy_hidden, ...). progress(stats) is called after each iteration with the progress.csv row as a
    dict. Ctrl-C raises KeyboardInterrupt after the current iteration (or Python env step batch).
    A finished run in out_dir (default runs/<name>) is never replaced unless overwrite=True: of the
    same settings it is returned as it is (already_finished), of others ValueError names what differs.
    init_policy: a policy.bin (a run's or an expert's) whose policy and observation filter a fresh run
    starts from (a warm start: the critic starts afresh); recorded with its checksum in config.json.
    """
    _require(isinstance(env, str) or callable(env) or hasattr(env, "step"), "thor.train", "env",
             "a registered task id (str), an env with Gymnasium's API, or a class or function making one", env)
    _require(isinstance(algo, str), "thor.train", "algo", 'a str ("thor", "aggrevated" or "trpo")', algo)
    _require(k is None or _is_int(k), "thor.train", "k", "None or an int (the truncation horizon)", k)
    _require(_is_int(seed), "thor.train", "seed", "an int", seed)
    _require(out_dir is None or _is_path(out_dir), "thor.train", "out_dir", "None, a str or an os.PathLike",
             out_dir)
    _require(progress is None or callable(progress), "thor.train", "progress", "None or a callable", progress)
    _require(init_policy is None or _is_path(init_policy), "thor.train", "init_policy",
             "None or a policy.bin path (str or os.PathLike)", init_policy)
    if isinstance(oracle, tuple) and oracle and isinstance(oracle[0], Oracle):
        raise TypeError("thor.train: oracle must be an Oracle, an oracle file path or None, got a tuple: "
                        "thor.fit_oracle returns (Oracle, report); pass oracle=thor.fit_oracle(...)[0]")
    _require(oracle is None or isinstance(oracle, Oracle) or _is_path(oracle), "thor.train", "oracle",
             "an Oracle, an oracle file path (str or os.PathLike) or None", oracle)
    s = dict(settings)
    s["algo"] = algo
    s["seed"] = int(seed)
    if k is not None:
        s["horizon_k"] = int(k)
    make_env = None
    if isinstance(env, ThorEnv):
        s.setdefault("horizon", env.horizon)
        env = env.env_id
    elif not isinstance(env, str) and callable(env) and not hasattr(env, "step"):
        make_env, env = env, None
    elif isinstance(env, type):
        make_env, env = env, None
    if isinstance(oracle, os.PathLike):
        oracle = os.fspath(oracle)
    r = _thor.train(s, env, make_env, oracle, "" if out_dir is None else os.fspath(out_dir), progress,
                    bool(overwrite), "" if init_policy is None else os.fspath(init_policy))
    curve = read_progress(os.path.join(r["run_dir"], "progress.csv"))
    return TrainResult(r["run_dir"], r["config"], curve, r["diverged"], r["wall_s"], r["already_finished"],
                       r["oracle"])


def load_oracle(path):
    """An oracle file written by `thor oracle` (or Oracle.save): .values(obs, t) on NumPy batches."""
    _require(_is_path(path), "thor.load_oracle", "path", "a str or an os.PathLike", path)
    return _thor.load_oracle(os.fspath(path))


def fit_oracle(demos, **settings):
    """Fits V^e to demonstrations (a dict as load_demos gives, or a path) by TD learning; settings are
    `thor oracle --set` keys (method, discount, hidden, l2, ...). Returns (Oracle, report dict)."""
    _require(isinstance(demos, dict) or _is_path(demos), "thor.fit_oracle", "demos",
             "a demonstrations dict (as thor.load_demos returns) or a path (str or os.PathLike)", demos)
    if not isinstance(demos, dict):
        demos = load_demos(demos)
    return _thor.fit_oracle(demos, settings)


def load_demos(path):
    """Demonstrations from a file (`thor demos`) or a Minari dataset directory, as a dict:
    env_id, horizon, obs_dim, act_dim, action_n and episodes (dicts of NumPy arrays: observations
    (T+1, d), actions, rewards, terminations, truncations, time_steps)."""
    _require(_is_path(path), "thor.load_demos", "path", "a str or an os.PathLike", path)
    return _thor.load_demos(os.fspath(path))


def save_demos(path, demos):
    """Writes demonstrations (the dict of load_demos) to an HDF5 file in Minari's episode layout."""
    _require(_is_path(path), "thor.save_demos", "path", "a str or an os.PathLike", path)
    _require(isinstance(demos, dict), "thor.save_demos", "demos", "a demonstrations dict", demos)
    _thor.save_demos(os.fspath(path), demos)


def save_minari(root, dataset_id, demos, observation_space=None, action_space=None):
    """Writes a Minari dataset <root>/<dataset_id>/data/ (main_data.hdf5, metadata.json), which
    minari.load_dataset(dataset_id) reads with MINARI_DATASETS_PATH=root. A registered task's spaces
    are its own; pass a Python env's spaces for its demonstrations. Returns the data directory."""
    _require(_is_path(root), "thor.save_minari", "root", "a str or an os.PathLike", root)
    _require(isinstance(dataset_id, str), "thor.save_minari", "dataset_id", 'a str ("namespace/name-v0")',
             dataset_id)
    _require(isinstance(demos, dict), "thor.save_minari", "demos", "a demonstrations dict", demos)
    return _thor.save_minari(os.fspath(root), dataset_id, demos, observation_space, action_space)


def record_demos(env, policy, episodes, seed=0, env_id=None, horizon=None):
    """Rolls out policy(obs) -> action on a Gymnasium-style env for whole episodes (reset seeds
    seed, seed + 1, ...) and returns the demonstrations dict save_demos and fit_oracle take."""
    _require(hasattr(env, "reset") and hasattr(env, "step"), "thor.record_demos", "env",
             "an env with Gymnasium's reset/step", env)
    _require(callable(policy), "thor.record_demos", "policy", "a callable obs -> action", policy)
    _require(_is_int(episodes), "thor.record_demos", "episodes", "an int", episodes)
    _require(_is_int(seed), "thor.record_demos", "seed", "an int", seed)
    spec = getattr(env, "spec", None)
    horizon = horizon or getattr(env, "horizon", None) or getattr(spec, "max_episode_steps", None)
    if not horizon:
        raise ValueError("record_demos: the env has no time limit; pass horizon=H")
    env_id = env_id or getattr(env, "env_id", None) or getattr(spec, "id", None) or type(env).__name__
    action_n = int(env.action_space.n) if hasattr(env.action_space, "n") else 0
    out = []
    for e in range(episodes):
        obs, _ = env.reset(seed=seed + e)
        obs_list, acts, rews, terms, truncs = [np.asarray(obs, dtype=np.float64)], [], [], [], []
        for t in range(horizon):
            a = policy(obs)
            obs, r, term, trunc, _ = env.step(a)
            trunc = bool(trunc) or t + 1 == horizon
            obs_list.append(np.asarray(obs, dtype=np.float64))
            acts.append(a)
            rews.append(float(r))
            terms.append(bool(term))
            truncs.append(trunc)
            if term or trunc:
                break
        actions = np.asarray(acts, dtype=np.int64 if action_n else np.float64)
        out.append({"id": e, "seed": seed + e, "observations": np.stack(obs_list), "actions": actions,
                    "rewards": np.asarray(rews), "terminations": np.asarray(terms),
                    "truncations": np.asarray(truncs)})
    return {"env_id": env_id, "horizon": int(horizon), "action_n": action_n, "episodes": out}


register_gymnasium_envs()
