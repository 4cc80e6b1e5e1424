#include "thor/data/minari.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "testing/run_cli.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/json_config.h"

namespace thor::data {
namespace {

using ::testing::HasSubstr;

// Two Discrete(3) episodes of a made-up task with float32-exact observations; ids 5 and 9 (Minari
// numbers them 0, 1).
Demonstrations MakeDemos() {
  Demonstrations d;
  d.info.env_id = "Toy-v0";
  d.info.horizon = 4;
  d.info.obs_dim = 2;
  d.info.act_dim = 1;
  d.info.action_n = 3;
  for (int e = 0; e < 2; ++e) {
    Episode ep;
    ep.id = e == 0 ? 5 : 9;
    ep.seed = 100 + e;
    const int steps = 3 + e;
    ep.observations.resize(2, steps + 1);
    for (int j = 0; j <= steps; ++j) {
      ep.observations(0, j) = 10 * e + j + 0.25;
      ep.observations(1, j) = -0.5 * j;
    }
    ep.actions.resize(1, steps);
    ep.rewards.resize(steps);
    for (int t = 0; t < steps; ++t) {
      ep.actions(0, t) = (t + e) % 3;
      ep.rewards(t) = 0.125 * (t + 1);
    }
    ep.terminations.assign(steps, 0);
    ep.truncations.assign(steps, 0);
    (e == 0 ? ep.terminations : ep.truncations).back() = 1;
    for (int j = 0; j <= steps; ++j) ep.time_steps.push_back(j);
    d.episodes.push_back(ep);
  }
  return d;
}

class MinariTest : public ::testing::Test {
 protected:
  void SetUp() override { root_ = thor::testing::MakeTempDir("minari"); }
  void TearDown() override { std::filesystem::remove_all(root_); }
  std::string root_;
};

TEST_F(MinariTest, WritesMinarisMetadataAndReadsItBack) {
  MinariDatasetSpec spec;
  spec.dataset_id = "thor/toy/expert-v0";
  spec.observation_space.dtype = "float32";
  const double inf = std::numeric_limits<double>::infinity();
  spec.observation_space.low = Vec::Constant(2, -inf);
  spec.observation_space.high = (Vec(2) << 20.0, inf).finished();
  const Demonstrations demos = MakeDemos();
  SaveMinariDataset(root_, demos, spec);

  const std::string data = root_ + "/thor/toy/expert-v0/data";
  EXPECT_EQ(MinariDataPath(root_, spec.dataset_id), data);
  ASSERT_TRUE(FileExists(data + "/main_data.hdf5"));
  const Json meta = ReadJsonFile(data + "/metadata.json");
  EXPECT_EQ(meta["dataset_id"], "thor/toy/expert-v0");
  EXPECT_EQ(meta["total_episodes"], 2);
  EXPECT_EQ(meta["total_steps"], 7);
  EXPECT_EQ(meta["data_format"], "hdf5");
  EXPECT_EQ(meta["minari_version"], "0.5.3");
  // spaces are JSON strings, as Minari's serialize_space writes them (Python's Infinity for inf)
  EXPECT_EQ(meta["observation_space"],
            R"({"type": "Box", "dtype": "float32", "shape": [2], "low": [-Infinity, -Infinity], "high": [20, Infinity]})");
  EXPECT_EQ(meta["action_space"], R"({"type": "Discrete", "dtype": "int64", "start": 0, "n": 3})");
  const Json env_spec = Json::parse(meta["env_spec"].get<std::string>());
  EXPECT_EQ(env_spec["id"], "thor/Toy-v0");
  EXPECT_EQ(env_spec["max_episode_steps"], 4);
  EXPECT_EQ(env_spec["kwargs"]["env_id"], "Toy-v0");
  for (const char* key : {"entry_point", "reward_threshold", "nondeterministic", "order_enforce",
                          "disable_env_checker", "additional_wrappers", "vector_entry_point"})
    EXPECT_TRUE(env_spec.contains(key)) << key;

  // the dataset directory, its data/ directory, and ReadDemonstrations on either
  for (const std::string& path : {root_ + "/thor/toy/expert-v0", data}) {
    SCOPED_TRACE(path);
    EXPECT_TRUE(IsMinariDataset(path));
    const Demonstrations back = ReadDemonstrations(path);
    EXPECT_EQ(back.info.env_id, "Toy-v0");
    EXPECT_EQ(back.info.horizon, 4);
    EXPECT_EQ(back.info.obs_dim, 2);
    EXPECT_EQ(back.info.action_n, 3);
    ASSERT_EQ(back.episodes.size(), 2u);
    EXPECT_EQ(back.episodes[0].id, 0);
    EXPECT_EQ(back.episodes[1].id, 1);
    for (size_t e = 0; e < 2; ++e) {
      EXPECT_EQ(back.episodes[e].observations, demos.episodes[e].observations);
      EXPECT_EQ(back.episodes[e].actions, demos.episodes[e].actions);
      EXPECT_EQ(back.episodes[e].rewards, demos.episodes[e].rewards);
      EXPECT_EQ(back.episodes[e].terminations, demos.episodes[e].terminations);
    }
  }
}

TEST_F(MinariTest, EveryNamespaceGetsANamespaceMetadataFile) {
  EXPECT_EQ(MinariNamespaces("thor/acrobot/expert-v0"), (std::vector<std::string>{"thor", "thor/acrobot"}));
  EXPECT_EQ(MinariNamespaces("acrobot-v0"), std::vector<std::string>{});

  MinariDatasetSpec spec;
  spec.dataset_id = "thor/toy/expert-v0";
  SaveMinariDataset(root_, MakeDemos(), spec);
  // {} in thor/ and thor/toy/, as Minari's create_namespace writes it; none in the dataset's directory
  for (const char* ns : {"/thor", "/thor/toy"}) {
    SCOPED_TRACE(ns);
    EXPECT_EQ(ReadFile(root_ + ns + "/namespace_metadata.json"), "{}");
  }
  EXPECT_FALSE(FileExists(root_ + "/thor/toy/expert-v0/namespace_metadata.json"));
  EXPECT_FALSE(FileExists(root_ + "/namespace_metadata.json"));

  // a namespace's existing metadata is kept when another dataset joins it
  WriteFileAtomic(root_ + "/thor/namespace_metadata.json", R"({"description": "THOR-cpp's datasets"})");
  spec.dataset_id = "thor/toy/random-v1";
  SaveMinariDataset(root_, MakeDemos(), spec);
  EXPECT_EQ(ReadJsonFile(root_ + "/thor/namespace_metadata.json")["description"], "THOR-cpp's datasets");
  EXPECT_EQ(ReadFile(root_ + "/thor/toy/namespace_metadata.json"), "{}");

  // a dataset without a namespace writes none
  const std::string other = root_ + "/flat";
  spec.dataset_id = "toy-v2";
  SaveMinariDataset(other, MakeDemos(), spec);
  EXPECT_FALSE(FileExists(other + "/namespace_metadata.json"));
  EXPECT_FALSE(FileExists(other + "/toy-v2/namespace_metadata.json"));
}

TEST_F(MinariTest, TheTaskComesFromEnvSpecWithoutThorsKwargs) {
  // a dataset as Minari writes it for Gymnasium's own task: env_spec id and max_episode_steps only
  MinariDatasetSpec spec;
  spec.dataset_id = "toy-v1";
  SaveMinariDataset(root_, MakeDemos(), spec);
  const std::string data = root_ + "/toy-v1/data";
  Json meta = ReadJsonFile(data + "/metadata.json");
  meta["env_spec"] = R"({"id": "CartPole-v1", "max_episode_steps": 4, "kwargs": {}})";
  WriteFileAtomic(data + "/metadata.json", meta.dump());
  EXPECT_EQ(ReadDemonstrations(data).info.env_id, "CartPole-v1");

  meta["env_spec"] = R"({"id": "CartPole-v1", "kwargs": {}})";
  WriteFileAtomic(data + "/metadata.json", meta.dump());
  try {
    ReadDemonstrations(data);
    FAIL() << "no horizon accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("gives no max_episode_steps"));
  }
}

TEST_F(MinariTest, BadInputIsRefusedWithAMessage) {
  MinariDatasetSpec spec;
  // a space, no version (Minari's parse_dataset_id needs one), an empty namespace
  for (const char* id : {"no spaces allowed-v0", "thor/acrobot/expert", "/expert-v0"}) {
    SCOPED_TRACE(id);
    spec.dataset_id = id;
    try {
      SaveMinariDataset(root_, MakeDemos(), spec);
      FAIL();
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("is malformed"));
    }
  }
  std::filesystem::create_directories(root_ + "/empty/data");
  try {
    LoadMinariDataset(root_ + "/empty");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no metadata.json"));
  }
}

}  // namespace
}  // namespace thor::data
