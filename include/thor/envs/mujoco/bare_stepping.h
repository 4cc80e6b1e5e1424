// The simulator's floor under a MuJoCo task: a bare loop of mj_step on the task's own model with its
// frame skip, no observation, reward, time limit or observation filter. The loop starts from the env's
// reset state, applies pre-drawn uniform actions of the task's action box, and goes back to that
// state every 1000 steps, as BM_BareMjStep of bench/mujoco_bench.cc does (a falling Hopper spends
// most of a segment in contact, which is what training's early batches step too).
#ifndef THOR_ENVS_MUJOCO_BARE_STEPPING_H_
#define THOR_ENVS_MUJOCO_BARE_STEPPING_H_

#include <cstdint>
#include <string>

namespace thor::envs {

struct BareSteppingResult {
  std::string env;
  long long steps = 0;     // env steps (each frame_skip mj_step calls)
  int frame_skip = 0;
  double seconds = 0;      // the calling thread's CPU time for the whole loop
  double SecondsPerStep() const { return steps > 0 ? seconds / double(steps) : 0.0; }
};

// Whether the registered task `env_id` steps a MuJoCo model (a sparse-reward task: its dense twin's).
bool IsMujocoTask(const std::string& env_id);

// Times `steps` bare env steps of the registered MuJoCo task `env_id` in the calling thread (its CPU
// clock, so time taken by other processes on a shared core is not counted). Throws thor::Error for an
// unknown id or one that is not a MuJoCo task, and for steps < 1.
BareSteppingResult TimeBareStepping(const std::string& env_id, long long steps, uint64_t seed = 1);

}  // namespace thor::envs

#endif  // THOR_ENVS_MUJOCO_BARE_STEPPING_H_
