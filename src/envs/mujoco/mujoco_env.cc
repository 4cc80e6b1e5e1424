#include "thor/envs/mujoco/mujoco_env.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>

#include "thor/core/check.h"
#include "thor/core/data_files.h"
#include "thor/core/error.h"

namespace thor::envs {
namespace {

namespace fs = std::filesystem;

constexpr int kErrorSize = 1024;

// Box of the actuators' control ranges, as float32 bounds (Gymnasium's dtype).
Space ActionSpace(const mjModel& model) {
  Vec low(model.nu), high(model.nu);
  for (int i = 0; i < model.nu; ++i) {
    low[i] = static_cast<float>(model.actuator_ctrlrange[2 * i]);
    high[i] = static_cast<float>(model.actuator_ctrlrange[2 * i + 1]);
  }
  return Space::Box(low, high);
}

Space UnboundedBox(int dim) {
  const double inf = std::numeric_limits<double>::infinity();
  return Space::Box(Vec::Constant(dim, -inf), Vec::Constant(dim, inf));
}

}  // namespace

std::vector<std::string> MujocoAssetDirs() { return DataDirs("THOR_ASSET_DIR", "assets/mujoco"); }

std::string FindMujocoAsset(const std::string& file_name) {
  return FindDataFile("THOR_ASSET_DIR", "assets/mujoco", file_name, "MuJoCo model file");
}

std::shared_ptr<const mjModel> LoadMujocoModelFile(const std::string& path) {
  std::error_code fs_error;
  if (!fs::is_regular_file(path, fs_error)) throw Error(Str("MuJoCo model file '", path, "' does not exist"));
  char error[kErrorSize] = "";
  mjModel* model = mj_loadXML(path.c_str(), /*vfs=*/nullptr, error, kErrorSize);
  if (model == nullptr)
    throw Error(Str("cannot load MuJoCo model '", path, "': ", error[0] != '\0' ? error : "unknown error"));
  return std::shared_ptr<const mjModel>(model, [](const mjModel* m) { mj_deleteModel(const_cast<mjModel*>(m)); });
}

std::shared_ptr<const mjModel> LoadMujocoModel(const std::string& file_name) {
  const std::string path = FindMujocoAsset(file_name);
  // one compiled model per file while any env uses it (mj_step only reads the model)
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const mjModel>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (std::shared_ptr<const mjModel> model = cache[path].lock()) return model;
  std::shared_ptr<const mjModel> model = LoadMujocoModelFile(path);
  cache[path] = model;
  return model;
}

double SumOfSquares(const Eigen::Ref<const Vec>& x) {
  double sum = 0.0;
  for (Index i = 0; i < x.size(); ++i) sum += x[i] * x[i];
  return sum;
}

MujocoEnv::MujocoEnv(EnvSpec spec, std::shared_ptr<const mjModel> model, int frame_skip, int obs_dim)
    : Env(std::move(spec), UnboundedBox(obs_dim), ActionSpace(*model)),
      model_(std::move(model)),
      frame_skip_(frame_skip) {
  THOR_CHECK_GT(frame_skip_, 0);
  data_ = mj_makeData(model_.get());
  THOR_CHECK(data_ != nullptr);
  init_qpos_ = Eigen::Map<const Vec>(model_->qpos0, model_->nq);
  init_qvel_ = Vec::Zero(model_->nv);
  reset_qpos_.resize(model_->nq);
  reset_qvel_.resize(model_->nv);
  mj_forward(model_.get(), data_);
}

MujocoEnv::~MujocoEnv() { mj_deleteData(data_); }

Vec MujocoEnv::GetState() const {
  Vec state(state_dim());
  state << qpos(), qvel();
  return state;
}

void MujocoEnv::SetState(const Eigen::Ref<const Vec>& state) {
  THOR_CHECK_EQ(state.size(), state_dim());
  SetState(state.head(model_->nq), state.tail(model_->nv));
}

void MujocoEnv::SetState(const Eigen::Ref<const Vec>& qpos_in, const Eigen::Ref<const Vec>& qvel_in) {
  THOR_CHECK_EQ(qpos_in.size(), model_->nq);
  THOR_CHECK_EQ(qvel_in.size(), model_->nv);
  // a fresh mjData: no warm start, time 0
  mj_resetData(model_.get(), data_);
  for (int i = 0; i < model_->nq; ++i) data_->qpos[i] = qpos_in[i];
  for (int i = 0; i < model_->nv; ++i) data_->qvel[i] = qvel_in[i];
  mj_forward(model_.get(), data_);
}

Vec MujocoEnv::GetFullState() const {
  const int nq = model_->nq, nv = model_->nv, na = model_->na;
  Vec state(full_state_dim());
  state[0] = data_->time;
  state.segment(1, nq) = qpos();
  state.segment(1 + nq, nv) = qvel();
  state.segment(1 + nq + nv, na) = Eigen::Map<const Vec>(data_->act, na);
  state.segment(1 + nq + nv + na, nv) = Eigen::Map<const Vec>(data_->qacc_warmstart, nv);
  return state;
}

void MujocoEnv::SetFullState(const Eigen::Ref<const Vec>& full_state) {
  THOR_CHECK_EQ(full_state.size(), full_state_dim());
  const int nq = model_->nq, nv = model_->nv, na = model_->na;
  mj_resetData(model_.get(), data_);
  data_->time = full_state[0];
  for (int i = 0; i < nq; ++i) data_->qpos[i] = full_state[1 + i];
  for (int i = 0; i < nv; ++i) data_->qvel[i] = full_state[1 + nq + i];
  for (int i = 0; i < na; ++i) data_->act[i] = full_state[1 + nq + nv + i];
  for (int i = 0; i < nv; ++i) data_->qacc_warmstart[i] = full_state[1 + nq + nv + na + i];
  // the derived quantities of the state, for Observe; the next mj_step computes them again
  mj_forward(model_.get(), data_);
  // set again in case mj_forward's solver wrote it: the next step must start from the recorded one
  for (int i = 0; i < nv; ++i) data_->qacc_warmstart[i] = full_state[1 + nq + nv + na + i];
}

std::vector<std::string> MujocoEnv::state_names() const {
  std::vector<std::string> qpos_names(model_->nq), qvel_names(model_->nv);
  for (int j = 0; j < model_->njnt; ++j) {
    const char* name = mj_id2name(model_.get(), mjOBJ_JOINT, j);
    const std::string joint = name != nullptr ? name : Str("joint", j);
    const int qadr = model_->jnt_qposadr[j];
    const int vadr = model_->jnt_dofadr[j];
    switch (model_->jnt_type[j]) {
      case mjJNT_FREE: {
        const char* pos[] = {"_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"};
        const char* vel[] = {"_vx", "_vy", "_vz", "_wx", "_wy", "_wz"};
        for (int k = 0; k < 7; ++k) qpos_names[qadr + k] = joint + pos[k];
        for (int k = 0; k < 6; ++k) qvel_names[vadr + k] = joint + vel[k];
        break;
      }
      case mjJNT_BALL: {
        const char* pos[] = {"_qw", "_qx", "_qy", "_qz"};
        const char* vel[] = {"_wx", "_wy", "_wz"};
        for (int k = 0; k < 4; ++k) qpos_names[qadr + k] = joint + pos[k];
        for (int k = 0; k < 3; ++k) qvel_names[vadr + k] = joint + vel[k];
        break;
      }
      default:  // slide and hinge: one coordinate each
        qpos_names[qadr] = joint;
        qvel_names[vadr] = joint + "_dot";
    }
  }
  qpos_names.insert(qpos_names.end(), qvel_names.begin(), qvel_names.end());
  return qpos_names;
}

void MujocoEnv::DoSimulation(const Eigen::Ref<const Vec>& action) {
  THOR_CHECK_EQ(action.size(), model_->nu);
  // the raw action: MuJoCo clamps ctrl to ctrlrange inside mj_step
  for (int i = 0; i < model_->nu; ++i) data_->ctrl[i] = action[i];
  for (int i = 0; i < frame_skip_; ++i) mj_step(model_.get(), data_);
  if (post_constraint_forces_) mj_rnePostConstraint(model_.get(), data_);
  // MuJoCo drops the contacts or constraints that do not fit its buffers with a warning only: the
  // dynamics would change without a word, so a model whose <size> is too small is a bug here
  THOR_CHECK_MSG(data_->warning[mjWARN_CONTACTFULL].number == 0 && data_->warning[mjWARN_CNSTRFULL].number == 0,
                 id() << ": MuJoCo's contact or constraint buffer is full (" << data_->ncon << " contacts of nconmax "
                      << model_->nconmax << ", " << data_->nefc << " rows of njmax " << model_->njmax
                      << "): raise <size> in its MJCF file");
}

void MujocoEnv::ResetUniform(Rng& rng, double scale) {
  for (int i = 0; i < model_->nq; ++i) reset_qpos_[i] = init_qpos_[i] + rng.Uniform(-scale, scale);
  for (int i = 0; i < model_->nv; ++i) reset_qvel_[i] = init_qvel_[i] + rng.Uniform(-scale, scale);
  SetState(reset_qpos_, reset_qvel_);
}

void MujocoEnv::ResetUniformNormal(Rng& rng, double scale) {
  for (int i = 0; i < model_->nq; ++i) reset_qpos_[i] = init_qpos_[i] + rng.Uniform(-scale, scale);
  for (int i = 0; i < model_->nv; ++i) reset_qvel_[i] = init_qvel_[i] + rng.Normal() * scale;
  SetState(reset_qpos_, reset_qvel_);
}

}  // namespace thor::envs
