// The <size> of each MJCF file (constraint rows njmax, contacts nconmax, stack nstack) against what its
// model uses: the use measured over long rollouts stays within half of each size, the sizes change no
// trajectory (MuJoCo's default sizes give the same states bit for bit), a copy's mjData stays small, and a
// buffer too small aborts instead of dropping contacts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "mujoco_test_util.h"
#include "thor/core/rng.h"
#include "thor/envs/mujoco/mujoco_env.h"

namespace thor::envs {
namespace {

using testing::MujocoRegistry;
using testing::RandomAction;

struct ModelFile {
  const char* file;
  const char* task;  // a task on the model
};

const std::vector<ModelFile>& ModelFiles() {
  static const std::vector<ModelFile> files = {{"inverted_pendulum.xml", "InvertedPendulum-v5"},
                                               {"inverted_double_pendulum.xml", "InvertedDoublePendulum-v5"},
                                               {"swimmer.xml", "Swimmer-v5"},
                                               {"hopper.xml", "Hopper-v5"}};
  return files;
}

// The most of each buffer a model used.
struct Use {
  int efc = 0;    // constraint rows
  int con = 0;    // contacts
  int stack = 0;  // stack numbers

  void Add(const mjData& d) {
    efc = std::max(efc, d.maxuse_efc);
    con = std::max(con, d.maxuse_con);
    stack = std::max(stack, d.maxuse_stack);
  }
};

[[maybe_unused]] std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A directory of its own for files made by one test, removed with it.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string Write(const std::string& file, const std::string& text) const {
    std::ofstream((path_ / file).string()) << text;
    return (path_ / file).string();
  }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// A start state around qpos0 (U(-scale, scale) on every coordinate, the same on qvel).
void RandomStart(const mjModel* m, mjData* d, Rng& rng, double scale) {
  mj_resetData(m, d);
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i] + rng.Uniform(-scale, scale);
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = rng.Uniform(-scale, scale);
  mj_forward(m, d);
}

// Actions held for 25 steps, each at a bound of its control range half of the time and uniform inside
// it otherwise: full-effort swings, tumbles and hops rather than the jitter of a fresh action each step.
void HeldAction(const mjModel* m, mjData* d, Rng& rng, int t) {
  if (t % 25 != 0) return;
  for (int u = 0; u < m->nu; ++u) {
    const double lo = m->actuator_ctrlrange[2 * u], hi = m->actuator_ctrlrange[2 * u + 1];
    d->ctrl[u] = rng.Uniform(0, 1) < 0.5 ? (rng.Uniform(0, 1) < 0.5 ? lo : hi) : rng.Uniform(lo, hi);
  }
}

// How long the use is measured: the unit test's rollouts, or (THOR_LONG_SIZES, the slow test) longer
// ones from wilder starts as well.
#ifdef THOR_LONG_SIZES
#define THOR_SIZES_SUITE MujocoModelSizesLongTest
constexpr int kBareEpisodes = 40, kBareSteps = 20000, kTaskSteps = 500000;
const std::vector<double> kStartScales = {0.1, 1.0, 3.0};
#else
#define THOR_SIZES_SUITE MujocoModelSizesTest
constexpr int kBareEpisodes = 5, kBareSteps = 5000, kTaskSteps = 20000;
const std::vector<double> kStartScales = {0.1, 1.0};
#endif

// The bare model without the tasks' termination, so that a fallen hopper lies, rolls and kicks on the
// floor, where the model makes the most contacts. `episodes` starts at each scale, `steps` mj_step each.
Use BareUse(const mjModel* m, int episodes, int steps, uint64_t seed) {
  Use use;
  mjData* d = mj_makeData(m);
  Rng rng(seed);
  for (double scale : kStartScales) {
    for (int e = 0; e < episodes; ++e) {
      RandomStart(m, d, rng, scale);
      for (int t = 0; t < steps; ++t) {
        HeldAction(m, d, rng, t);
        mj_step(m, d);
      }
      use.Add(*d);  // before the next start: mj_resetData clears the counts
    }
  }
  mj_deleteData(d);
  return use;
}

// The task as runs step it: uniformly random actions, episodes to termination or the time limit.
Use TaskUse(const std::string& task, int steps, uint64_t seed) {
  Use use;
  std::unique_ptr<Env> env = MujocoRegistry().Make(task);
  const MujocoEnv& mj = *dynamic_cast<const MujocoEnv*>(env.get());
  Vec obs(env->obs_dim());
  Rng rng(seed);
  env->Reset(seed, obs);
  for (int t = 0; t < steps; ++t) {
    const StepResult r = env->Step(RandomAction(*env, rng), obs);
    if (r.terminated || r.truncated) {
      use.Add(*mj.data());
      env->Reset(obs);
    }
  }
  use.Add(*mj.data());
  return use;
}

TEST(THOR_SIZES_SUITE, UseStaysWithinHalfOfEverySize) {
  for (const ModelFile& f : ModelFiles()) {
    std::shared_ptr<const mjModel> model = LoadMujocoModel(f.file);
    const mjModel* m = model.get();
    Use use = BareUse(m, kBareEpisodes, kBareSteps, /*seed=*/1);
    const Use task = TaskUse(f.task, kTaskSteps, /*seed=*/2);
    use.efc = std::max(use.efc, task.efc);
    use.con = std::max(use.con, task.con);
    use.stack = std::max(use.stack, task.stack);
    std::printf("%s: at most %d constraint rows of njmax %d, %d contacts of nconmax %d, %d stack numbers of nstack %d\n",
                f.file, use.efc, m->njmax, use.con, m->nconmax, use.stack, m->nstack);
    EXPECT_LE(2 * use.efc, m->njmax) << f.file << ": raise njmax in its <size>";
    EXPECT_LE(2 * use.con, m->nconmax) << f.file << ": raise nconmax in its <size>";
    EXPECT_LE(2 * use.stack, m->nstack) << f.file << ": raise nstack in its <size>";
    // the measurement saw the model's constraints at all (a model with limits or contacts uses rows)
    EXPECT_GT(use.efc, 0) << f.file;
    EXPECT_GT(use.stack, 0) << f.file;
  }
}

#ifndef THOR_LONG_SIZES
TEST(MujocoModelSizesTest, SizesChangeNoTrajectory) {
  TempDir dir("thor_default_sizes");
  for (const ModelFile& f : ModelFiles()) {
    const std::string text = ReadText(FindMujocoAsset(f.file));
    const std::string defaults = std::regex_replace(text, std::regex("<size [^>]*/>"), "");
    ASSERT_NE(defaults, text) << f.file << " has no <size> element";
    std::shared_ptr<const mjModel> sized = LoadMujocoModel(f.file);
    std::shared_ptr<const mjModel> big = LoadMujocoModelFile(dir.Write(f.file, defaults));
    ASSERT_GT(big->njmax, sized->njmax) << f.file;
    mjData* a = mj_makeData(sized.get());
    mjData* b = mj_makeData(big.get());
    Rng rng_a(3), rng_b(3);
    for (double scale : {0.1, 1.0}) {
      for (int e = 0; e < 3; ++e) {
        RandomStart(sized.get(), a, rng_a, scale);
        RandomStart(big.get(), b, rng_b, scale);
        for (int t = 0; t < 2000; ++t) {
          HeldAction(sized.get(), a, rng_a, t);
          HeldAction(big.get(), b, rng_b, t);
          mj_step(sized.get(), a);
          mj_step(big.get(), b);
          const int nq = sized->nq, nv = sized->nv;
          ASSERT_EQ(std::memcmp(a->qpos, b->qpos, sizeof(mjtNum) * nq), 0) << f.file << " step " << t;
          ASSERT_EQ(std::memcmp(a->qvel, b->qvel, sizeof(mjtNum) * nv), 0) << f.file << " step " << t;
        }
      }
    }
    mj_deleteData(a);
    mj_deleteData(b);
  }
}

TEST(MujocoModelSizesTest, EveryCopyIsSmall) {
  for (const ModelFile& f : ModelFiles()) {
    std::shared_ptr<const mjModel> model = LoadMujocoModel(f.file);
    mjData* d = mj_makeData(model.get());
    const double bytes = double(d->nbuffer) + double(sizeof(mjtNum)) * d->nstack;
    std::printf("%s: mjData buffer %d bytes, stack %d bytes\n", f.file, d->nbuffer, int(sizeof(mjtNum)) * d->nstack);
    // MuJoCo's default sizes make it 3.2 MB, which thousands of copies at once cannot afford
    EXPECT_LT(bytes, 256e3) << f.file;
    mj_deleteData(d);
  }
}

TEST(MujocoModelSizesDeathTest, AFullConstraintBufferAborts) {
  TempDir dir("thor_small_sizes");
  const std::string text = ReadText(FindMujocoAsset("hopper.xml"));
  const std::string small = std::regex_replace(text, std::regex("njmax=\"[0-9]+\""), "njmax=\"4\"");
  ASSERT_NE(small, text);
  dir.Write("hopper.xml", small);
  EXPECT_DEATH(
      {
        setenv("THOR_ASSET_DIR", dir.path().c_str(), 1);
        mju_user_warning = [](const char*) {};  // MuJoCo's own log file stays unwritten
        std::unique_ptr<Env> env = MujocoRegistry().Make("Hopper-v5");
        Vec obs(env->obs_dim());
        Rng rng(4);
        env->Reset(4, obs);
        // the hopper falls onto its foot within a few hundred steps: two contacts of four rows each
        for (int t = 0; t < 1000; ++t) {
          const StepResult r = env->StepRaw(RandomAction(*env, rng), obs);
          (void)r;
        }
      },
      "constraint buffer is full");
}
#endif  // THOR_LONG_SIZES

}  // namespace
}  // namespace thor::envs
