// MujocoEnv: the shared base of the MuJoCo tasks, after Gymnasium 1.4.0's `MujocoEnv` (docs/tasks.md §5)
// on Debian's libmujoco 2.2.2 through its C API.
//
// * Model files are MJCF in assets/mujoco/, found by FindMujocoAsset (THOR_ASSET_DIR, then an install's
//   share/thor/assets/mujoco next to the executable, then the source tree). Compiled models are shared,
//   read-only, between copies of a task; each copy owns its mjData.
// * Action space: Box(ctrlrange) of the actuators (float32 bounds). Step writes the raw action into
//   `ctrl` (MuJoCo clamps it to ctrlrange inside the physics) and runs `frame_skip` mj_step calls, as
//   Gymnasium's do_simulation. Derived quantities in mjData (site_xpos, qfrc_constraint, ...) are
//   therefore those of the last RK4 stage of the last substep; they are read as they are, without a
//   fresh mj_forward.
// * Then mj_rnePostConstraint, as Gymnasium does. It only fills cacc, cfrc_int and cfrc_ext, which none
//   of these tasks reads, and costs about 1% (bench/mujoco_bench.cc); set_post_constraint_forces(false)
//   skips it.
// * State = qpos followed by qvel (na = 0 for every task here). SetState does mj_resetData (which
//   clears the solver warm start and the time), copies qpos and qvel, then mj_forward (docs/tasks.md §12.12), so
//   a state set by hand reproduces the trajectory of an env reset to that state bit for bit.
// * GetFullState / SetFullState add time, act and qacc_warmstart to the state: a copy restored with them
//   continues a trajectory bit for bit, the solver's warm start included.
// * Observations are float64. Reset noise is drawn from the Env's thor::Rng.
#ifndef THOR_ENVS_MUJOCO_MUJOCO_ENV_H_
#define THOR_ENVS_MUJOCO_MUJOCO_ENV_H_

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "thor/envs/env.h"

namespace thor::envs {

// Directories searched for model files, in order: $THOR_ASSET_DIR alone if it is set and non-empty;
// otherwise <dir of the executable>/../share/thor/assets/mujoco (an install), then the source tree's
// assets/mujoco (the build tree).
std::vector<std::string> MujocoAssetDirs();

// Path of the model file `file_name` in the first directory of MujocoAssetDirs() holding it; throws
// thor::Error naming the file and every directory searched if none does.
std::string FindMujocoAsset(const std::string& file_name);

// Compiles the MJCF file at `path`; throws thor::Error naming the path and MuJoCo's error text if the
// file is missing or does not compile.
std::shared_ptr<const mjModel> LoadMujocoModelFile(const std::string& path);

// FindMujocoAsset + LoadMujocoModelFile, with compiled models shared while any copy is alive.
std::shared_ptr<const mjModel> LoadMujocoModel(const std::string& file_name);

class MujocoEnv : public Env {
 public:
  ~MujocoEnv() override;
  MujocoEnv(const MujocoEnv&) = delete;
  MujocoEnv& operator=(const MujocoEnv&) = delete;

  int state_dim() const override { return model_->nq + model_->nv; }
  // qpos followed by qvel.
  Vec GetState() const override;
  // `state` = qpos followed by qvel (length state_dim()).
  void SetState(const Eigen::Ref<const Vec>& state) override;
  // Gymnasium's set_state, from a freshly reset mjData: mj_resetData, copy, mj_forward.
  void SetState(const Eigen::Ref<const Vec>& qpos, const Eigen::Ref<const Vec>& qvel);
  // time, qpos, qvel, act and the solver's warm start qacc_warmstart: what mj_step reads of mjData
  // beyond the controls it is given (mujoco 2.2 has no mj_getState, so the fields are copied), so that
  // a restored copy steps as the original does by construction, not only where the solver's result
  // does not depend on where it started (SetState starts it cold and at time 0).
  int full_state_dim() const override { return 1 + model_->nq + model_->nv + model_->na + model_->nv; }
  Vec GetFullState() const override;
  // From a freshly reset mjData, as SetState, then mj_forward; the warm start is set after it.
  void SetFullState(const Eigen::Ref<const Vec>& full_state) override;
  // Joint names for the qpos entries, then "<joint>_dot" for the qvel entries.
  std::vector<std::string> state_names() const override;

  const mjModel* model() const { return model_.get(); }
  const mjData* data() const { return data_; }
  int frame_skip() const { return frame_skip_; }
  // Time per env step: timestep · frame_skip.
  double dt() const { return model_->opt.timestep * frame_skip_; }
  // Whether each step ends with mj_rnePostConstraint (Gymnasium's cacc/cfrc_int/cfrc_ext); default on.
  void set_post_constraint_forces(bool on) { post_constraint_forces_ = on; }
  bool post_constraint_forces() const { return post_constraint_forces_; }
  // model.qpos0, the centre of the qpos reset distribution (qvel's is zero).
  const Vec& init_qpos() const { return init_qpos_; }

 protected:
  MujocoEnv(EnvSpec spec, std::shared_ptr<const mjModel> model, int frame_skip, int obs_dim);

  // ctrl = action (raw), frame_skip mj_step calls (then mj_rnePostConstraint if enabled).
  void DoSimulation(const Eigen::Ref<const Vec>& action);
  // Start state init + U(-scale, scale) on qpos and on qvel (qpos drawn first), then SetState.
  void ResetUniform(Rng& rng, double scale);
  // Start state: qpos = init + U(-scale, scale), qvel = init + scale · N(0, 1), then SetState.
  void ResetUniformNormal(Rng& rng, double scale);

  Eigen::Map<const Vec> qpos() const { return Eigen::Map<const Vec>(data_->qpos, model_->nq); }
  Eigen::Map<const Vec> qvel() const { return Eigen::Map<const Vec>(data_->qvel, model_->nv); }

 private:
  std::shared_ptr<const mjModel> model_;
  mjData* data_ = nullptr;
  int frame_skip_ = 1;
  bool post_constraint_forces_ = true;
  Vec init_qpos_;
  Vec init_qvel_;   // zeros: the resets add their draws to it, as Gymnasium's MujocoEnv does
  Vec reset_qpos_;  // scratch for the reset draws
  Vec reset_qvel_;
};

// Sum of squares summed left to right (numpy's sum of np.square for these short vectors).
double SumOfSquares(const Eigen::Ref<const Vec>& x);

}  // namespace thor::envs

#endif  // THOR_ENVS_MUJOCO_MUJOCO_ENV_H_
