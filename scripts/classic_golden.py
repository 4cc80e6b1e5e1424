#!/usr/bin/env python3
"""Golden trajectories of the classic-control tasks, for tests/envs/classic_golden.inc.

An independent pure-Python transcription of the Gymnasium 1.4.0 step functions as described in
docs/tasks.md §2-4 (no numpy, no Gymnasium: neither is available offline). Python floats
are IEEE doubles and math.sin/cos/pow are glibc's, so on this machine the numbers are what
Gymnasium's float64 code computes: np.cos/np.sin on float64 scalars are glibc here (no AVX-512
SVML), np.square(x) is x*x, and a numpy scalar's x**2 is libm pow(x, 2.0) (Python's float ** 2 is
the same libm call). float32 rounding goes through struct ('f' packs with a C cast: round to nearest).

Run:  python3 scripts/classic_golden.py > tests/envs/classic_golden.inc
"""
import math
import struct
import sys

PI = math.pi


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


# --- CartPole (docs/tasks.md §2) -------------------------------------------------------------
CP_GRAVITY = 9.8
CP_MASSCART = 1.0
CP_MASSPOLE = 0.1
CP_TOTAL_MASS = CP_MASSPOLE + CP_MASSCART
CP_LENGTH = 0.5
CP_POLEMASS_LENGTH = CP_MASSPOLE * CP_LENGTH
CP_FORCE_MAG = 10.0
CP_TAU = 0.02
CP_THETA_THRESHOLD = 12 * 2 * PI / 360
CP_X_THRESHOLD = 2.4


class CartPole:
    state_dim = 4

    def __init__(self, state, semi_implicit=False, sutton_barto=False):
        self.s = list(state)
        self.steps_beyond_terminated = None
        self.semi_implicit = semi_implicit
        self.sutton_barto = sutton_barto

    def step(self, a):
        x, x_dot, theta, theta_dot = self.s
        force = CP_FORCE_MAG if a == 1 else -CP_FORCE_MAG
        costheta = math.cos(theta)
        sintheta = math.sin(theta)
        temp = (force + CP_POLEMASS_LENGTH * (theta_dot * theta_dot) * sintheta) / CP_TOTAL_MASS
        thetaacc = (CP_GRAVITY * sintheta - costheta * temp) / (
            CP_LENGTH * (4.0 / 3.0 - CP_MASSPOLE * (costheta * costheta) / CP_TOTAL_MASS))
        xacc = temp - CP_POLEMASS_LENGTH * thetaacc * costheta / CP_TOTAL_MASS
        if not self.semi_implicit:
            x = x + CP_TAU * x_dot
            x_dot = x_dot + CP_TAU * xacc
            theta = theta + CP_TAU * theta_dot
            theta_dot = theta_dot + CP_TAU * thetaacc
        else:
            x_dot = x_dot + CP_TAU * xacc
            x = x + CP_TAU * x_dot
            theta_dot = theta_dot + CP_TAU * thetaacc
            theta = theta + CP_TAU * theta_dot
        self.s = [x, x_dot, theta, theta_dot]
        terminated = (x < -CP_X_THRESHOLD or x > CP_X_THRESHOLD or theta < -CP_THETA_THRESHOLD
                      or theta > CP_THETA_THRESHOLD)
        if not terminated:
            reward = 0.0 if self.sutton_barto else 1.0
        elif self.steps_beyond_terminated is None:
            self.steps_beyond_terminated = 0
            reward = -1.0 if self.sutton_barto else 1.0
        else:
            self.steps_beyond_terminated += 1
            reward = -1.0 if self.sutton_barto else 0.0
        return reward, terminated

    def obs(self):
        return [f32(v) for v in self.s]


# --- MountainCar (docs/tasks.md §3) ----------------------------------------------------------
MC_MIN_POSITION = -1.2
MC_MAX_POSITION = 0.6
MC_MAX_SPEED = 0.07
MC_GOAL_POSITION = 0.5
MC_FORCE = 0.001
MC_GRAVITY = 0.0025


def clip(v, lo, hi):
    return min(max(v, lo), hi)


class MountainCar:
    state_dim = 2

    def __init__(self, state, goal_velocity=0.0):
        self.s = list(state)
        self.goal_velocity = goal_velocity

    def step(self, a):
        position, velocity = self.s
        velocity += (a - 1) * MC_FORCE + math.cos(3 * position) * (-MC_GRAVITY)
        velocity = clip(velocity, -MC_MAX_SPEED, MC_MAX_SPEED)
        position += velocity
        position = clip(position, MC_MIN_POSITION, MC_MAX_POSITION)
        if position == MC_MIN_POSITION and velocity < 0:
            velocity = 0.0
        terminated = position >= MC_GOAL_POSITION and velocity >= self.goal_velocity
        self.s = [position, velocity]
        return -1.0, terminated

    def obs(self):
        return [f32(v) for v in self.s]


# --- Acrobot (docs/tasks.md §4) --------------------------------------------------------------
AC_DT = 0.2
AC_L1 = 1.0
AC_M1 = 1.0
AC_M2 = 1.0
AC_LC1 = 0.5
AC_LC2 = 0.5
AC_MOI = 1.0
AC_MAX_VEL_1 = 4 * PI
AC_MAX_VEL_2 = 9 * PI
AC_TORQUES = [-1.0, 0.0, 1]


def sq_pow(x):
    return math.pow(x, 2.0)


def sq_mul(x):
    return x * x


def acrobot_dsdt(y, book, sq):
    m1, m2, l1, lc1, lc2, i1, i2, g = AC_M1, AC_M2, AC_L1, AC_LC1, AC_LC2, AC_MOI, AC_MOI, 9.8
    a = y[4]
    theta1, theta2, dtheta1, dtheta2 = y[0], y[1], y[2], y[3]
    d1 = m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * math.cos(theta2)) + i1 + i2
    d2 = m2 * (lc2**2 + l1 * lc2 * math.cos(theta2)) + i2
    phi2 = m2 * lc2 * g * math.cos(theta1 + theta2 - PI / 2.0)
    phi1 = (-m2 * l1 * lc2 * sq(dtheta2) * math.sin(theta2)
            - 2 * m2 * l1 * lc2 * dtheta2 * dtheta1 * math.sin(theta2)
            + (m1 * lc1 + m2 * l1) * g * math.cos(theta1 - PI / 2) + phi2)
    if book:
        ddtheta2 = (a + d2 / d1 * phi1 - m2 * l1 * lc2 * sq(dtheta1) * math.sin(theta2) - phi2) / (
            m2 * lc2**2 + i2 - sq(d2) / d1)
    else:
        ddtheta2 = (a + d2 / d1 * phi1 - phi2) / (m2 * lc2**2 + i2 - sq(d2) / d1)
    ddtheta1 = -(d2 * ddtheta2 + phi1) / d1
    return [dtheta1, dtheta2, ddtheta1, ddtheta2, 0.0]


def wrap(x, m, big_m):
    diff = big_m - m
    while x > big_m:
        x = x - diff
    while x < m:
        x = x + diff
    return x


def bound(x, m, big_m):
    return min(max(x, m), big_m)


class Acrobot:
    state_dim = 4

    def __init__(self, state, book=True, sq=sq_pow):
        self.s = list(state)
        self.book = book
        self.sq = sq

    def step(self, a):
        y0 = self.s + [AC_TORQUES[a]]
        t = [0, AC_DT]
        dt = t[1] - t[0]
        dt2 = dt / 2.0
        f = lambda y: acrobot_dsdt(y, self.book, self.sq)
        k1 = f(y0)
        k2 = f([y0[i] + dt2 * k1[i] for i in range(5)])
        k3 = f([y0[i] + dt2 * k2[i] for i in range(5)])
        k4 = f([y0[i] + dt * k3[i] for i in range(5)])
        y = [y0[i] + dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) for i in range(5)]
        ns = y[:4]
        ns[0] = wrap(ns[0], -PI, PI)
        ns[1] = wrap(ns[1], -PI, PI)
        ns[2] = bound(ns[2], -AC_MAX_VEL_1, AC_MAX_VEL_1)
        ns[3] = bound(ns[3], -AC_MAX_VEL_2, AC_MAX_VEL_2)
        self.s = ns
        terminated = -math.cos(ns[0]) - math.cos(ns[1] + ns[0]) > 1.0
        return (-1.0 if not terminated else 0.0), terminated

    def obs(self):
        s = self.s
        return [f32(math.cos(s[0])), f32(math.sin(s[0])), f32(math.cos(s[1])), f32(math.sin(s[1])),
                f32(s[2]), f32(s[3])]


# --- the cases ---------------------------------------------------------------------------------
def pow_sensitive_dtheta1(state, action):
    """First dtheta1 >= state[2] (walking up by ulps) for which one Acrobot step from `state` with
    libm pow(x, 2.0) gives another next state than with x*x."""
    x = state[2]
    while True:
        if math.pow(x, 2.0) != x * x:
            s = [state[0], state[1], x, state[3]]
            a, b = Acrobot(s), Acrobot(s, sq=sq_mul)
            a.step(action)
            b.step(action)
            if a.s != b.s:
                return x
        x = math.nextafter(x, math.inf)


def run(env, actions):
    """Steps `env` with a list of actions, or with a feedback policy (state -> action, steps)."""
    if callable(actions[0]):
        policy, steps = actions
        actions = None
    rows = []
    for t in range(steps if actions is None else len(actions)):
        a = policy(env.s) if actions is None else actions[t]
        reward, terminated = env.step(a)
        rows.append((a, list(env.s), env.obs(), reward, terminated))
    return rows


def cases():
    out = []
    alt = [i % 2 for i in range(40)]
    right = [1] * 40
    out.append(("CartPole-v1", "zero state, push right", [0.0, 0.0, 0.0, 0.0], {}, right[:12]))
    out.append(("CartPole-v1", "small state, alternating", [0.01, -0.02, 0.03, -0.04], {}, alt[:25]))
    # the pole falls: terminates on step 9 or so, then raw steps past termination (reward 0)
    out.append(("CartPole-v1", "falls to the right, steps past termination",
                [0.0, 0.3, 0.15, 0.9], {}, [0] * 8))
    out.append(("CartPole-v1", "cart leaves the track to the left", [-2.35, -1.8, 0.0, 0.0], {},
                [0] * 6))
    out.append(("CartPole-v1", "semi-implicit euler", [0.02, 0.1, -0.03, 0.2],
                {"semi_implicit": True}, alt[:8]))
    out.append(("CartPole-v1", "sutton-barto reward", [0.0, 0.3, 0.15, 0.9],
                {"sutton_barto": True}, [0] * 8))
    out.append(("MountainCar-v0", "rest in the valley", [-0.5, 0.0], {}, [1] * 10))
    out.append(("MountainCar-v0", "push left into the wall", [-1.15, -0.06], {}, [0] * 6))
    out.append(("MountainCar-v0", "speed clip and right edge", [0.45, 0.0695], {}, [2] * 5))
    out.append(("MountainCar-v0", "reaches the goal", [0.47, 0.02], {}, [2, 2, 1]))
    out.append(("MountainCar-v0", "mixed actions", [-0.4321, 0.0123], {}, [0, 1, 2, 2, 1, 0, 2, 2]))
    out.append(("MountainCar-v0", "goal_velocity 0.05: position reached but too slow",
                [0.47, 0.02], {"goal_velocity": 0.05}, [2, 2]))
    out.append(("Acrobot-v1", "zero state, torque +1", [0.0, 0.0, 0.0, 0.0], {}, [2] * 10))
    out.append(("Acrobot-v1", "small state, all torques",
                [f32(0.05), f32(-0.07), f32(0.03), f32(-0.09)], {}, [0, 1, 2, 2, 1, 0, 2, 0]))
    out.append(("Acrobot-v1", "angles wrap past pi", [3.1, -3.05, 2.0, -3.0], {}, [2, 2, 0, 0]))
    out.append(("Acrobot-v1", "velocities clamped", [0.5, 0.5, 12.0, 27.0], {}, [2, 2, 2]))
    out.append(("Acrobot-v1", "starts near the top: terminal", [2.9, 0.1, 0.0, 0.0], {}, [1, 1, 1]))
    out.append(("Acrobot-v1", "nips dynamics", [0.3, -0.2, 0.5, -0.4], {"book": False}, [2, 0, 1]))
    x = pow_sensitive_dtheta1([0.2, 0.3, 0.7, 0.4], 2)
    out.append(("Acrobot-v1", "dtheta1 where pow(x, 2) != x*x", [0.2, 0.3, x, 0.4], {}, [2, 1, 0, 2]))
    # long rollouts over the whole time limit
    out.append(("CartPole-v1", "long balancing rollout (feedback policy)",
                [0.01, 0.0, -0.01, 0.0], {}, (lambda s: int(s[2] + 0.5 * s[3] + 0.01 * s[1] > 0), 300)))
    out.append(("Acrobot-v1", "long energy-pumping rollout (feedback policy)",
                [f32(0.01), f32(-0.02), f32(0.0), f32(0.0)], {},
                (lambda s: 2 if s[2] >= 0 else 0, 300)))
    return out


def make(env_id, state, opts):
    if env_id.startswith("CartPole"):
        return CartPole(state, **opts)
    if env_id.startswith("MountainCar"):
        return MountainCar(state, **opts)
    return Acrobot(state, **opts)


def cxx(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    return float(v).hex()


def main():
    w = sys.stdout.write
    w("// Generated by scripts/classic_golden.py from an independent Python transcription of the\n")
    w("// Gymnasium 1.4.0 classic-control steps (docs/tasks.md §2-4). Do not edit: rerun the script.\n")
    w("// Doubles are hex literals, so they are exact. Rows are raw steps (no time limit).\n")
    for env_id, note, start, opts, actions in cases():
        rows = run(make(env_id, start, opts), actions)
        if "pow(x, 2)" in note:
            # the check is only worth something if x*x would have given another trajectory
            alt_rows = run(Acrobot(start, sq=sq_mul), actions)
            assert alt_rows[0][1] != rows[0][1], "pow and x*x agree: pick another dtheta1"
            assert math.pow(start[2], 2.0) != start[2] * start[2]
        w("{\"%s\", \"%s\", GoldenOptions{%s, %s, %s, %s},\n {%s},\n {\n" % (
            env_id, note, cxx(opts.get("semi_implicit", False)), cxx(opts.get("sutton_barto", False)),
            cxx(opts.get("goal_velocity", 0.0)), cxx(opts.get("book", True)),
            ", ".join(cxx(v) for v in start)))
        sys.stderr.write("%s / %s: %d steps, terminated at %s, last state %s\n" % (
            env_id, note, len(rows), [i + 1 for i, r in enumerate(rows) if r[4]][:3], [r[1] for r in rows[:3]]))
        for a, s, o, reward, terminated in rows:
            w("  {%d, {%s}, {%s}, %s, %s},\n" % (a, ", ".join(cxx(v) for v in s),
                                                 ", ".join(cxx(v) for v in o), cxx(reward),
                                                 cxx(terminated)))
        w(" }},\n")


if __name__ == "__main__":
    main()
