#include "thor/data/demonstrations.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "testing/run_cli.h"
#include "thor/core/error.h"

namespace thor::data {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// Two episodes on a made-up task: obs_dim 2, Discrete(3); the first terminates after 3 steps, the
// second is truncated at the horizon 4. Every value is distinct so that a transposition shows.
Demonstrations MakeDiscrete() {
  Demonstrations d;
  d.info.env_id = "Toy-v0";
  d.info.horizon = 4;
  d.info.obs_dim = 2;
  d.info.act_dim = 1;
  d.info.action_n = 3;
  d.info.producer = R"({"steps":7})";
  d.info.commit = "abc123";
  for (int e = 0; e < 2; ++e) {
    Episode ep;
    ep.id = e;
    ep.seed = 100 + e;
    const int steps = e == 0 ? 3 : 4;
    ep.observations.resize(2, steps + 1);
    for (int j = 0; j <= steps; ++j) {
      ep.observations(0, j) = 10 * e + j + 0.25;
      ep.observations(1, j) = -(10 * e + j) - 0.5;
    }
    ep.actions.resize(1, steps);
    ep.rewards.resize(steps);
    for (int t = 0; t < steps; ++t) {
      ep.actions(0, t) = (t + e) % 3;
      ep.rewards(t) = 0.125 * (t + 1) + e;
    }
    ep.terminations.assign(steps, 0);
    ep.truncations.assign(steps, 0);
    if (e == 0) ep.terminations.back() = 1;
    else ep.truncations.back() = 1;
    for (int j = 0; j <= steps; ++j) ep.time_steps.push_back(j);
    d.episodes.push_back(ep);
  }
  return d;
}

class DemonstrationsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = thor::testing::MakeTempDir("demos");
    path_ = dir_ + "/demos.h5";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Opens the saved file read-write for surgery; the handle is closed by the caller.
  hid_t OpenRw() const {
    const hid_t file = H5Fopen(path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    EXPECT_GE(file, 0);
    return file;
  }

  // Replaces `loc/name` by a float64 dataset of the given shape filled with zeros.
  void Replace(const std::string& name, std::vector<hsize_t> dims) const {
    const hid_t file = OpenRw();
    ASSERT_GE(H5Ldelete(file, name.c_str(), H5P_DEFAULT), 0);
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t set = H5Dcreate2(file, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT);
    hsize_t n = 1;
    for (hsize_t d : dims) n *= d;
    std::vector<double> zeros(n, 0.0);
    H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data());
    H5Dclose(set);
    H5Sclose(space);
    H5Fclose(file);
  }

  std::string LoadError() const {
    try {
      LoadDemonstrations(path_);
    } catch (const Error& e) {
      return e.what();
    }
    ADD_FAILURE() << "loading " << path_ << " did not throw";
    return "";
  }

  std::string dir_;
  std::string path_;
};

TEST_F(DemonstrationsTest, RoundTripIsExact) {
  const Demonstrations d = MakeDiscrete();
  SaveDemonstrations(path_, d);
  const Demonstrations back = LoadDemonstrations(path_);
  EXPECT_EQ(back.info.env_id, "Toy-v0");
  EXPECT_EQ(back.info.horizon, 4);
  EXPECT_EQ(back.info.obs_dim, 2);
  EXPECT_EQ(back.info.act_dim, 1);
  EXPECT_EQ(back.info.action_n, 3);
  EXPECT_EQ(back.info.producer, R"({"steps":7})");
  EXPECT_EQ(back.info.commit, "abc123");
  ASSERT_EQ(back.episodes.size(), 2u);
  EXPECT_EQ(back.total_steps(), 7);
  for (size_t e = 0; e < 2; ++e) {
    const Episode& a = d.episodes[e];
    const Episode& b = back.episodes[e];
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.seed, a.seed);
    EXPECT_EQ(b.observations, a.observations);
    EXPECT_EQ(b.actions, a.actions);
    EXPECT_EQ(b.rewards, a.rewards);
    EXPECT_EQ(b.terminations, a.terminations);
    EXPECT_EQ(b.truncations, a.truncations);
    EXPECT_EQ(b.time_steps, a.time_steps);
  }
  EXPECT_TRUE(back.episodes[0].Finished(4));  // terminated
  EXPECT_TRUE(back.episodes[1].Finished(4));  // reached H
  EXPECT_FALSE(std::filesystem::exists(path_ + ".tmp." + std::to_string(::getpid())));
}

TEST_F(DemonstrationsTest, LayoutIsMinarisRowMajor) {
  SaveDemonstrations(path_, MakeDiscrete());
  const hid_t file = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  // observations: (T+1, obs_dim) with row j = s_j
  const hid_t obs = H5Dopen2(file, "episode_1/observations", H5P_DEFAULT);
  ASSERT_GE(obs, 0);
  const hid_t space = H5Dget_space(obs);
  hsize_t dims[2] = {0, 0};
  ASSERT_EQ(H5Sget_simple_extent_ndims(space), 2);
  H5Sget_simple_extent_dims(space, dims, nullptr);
  EXPECT_EQ(dims[0], 5u);
  EXPECT_EQ(dims[1], 2u);
  double raw[10];
  H5Dread(obs, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw);
  EXPECT_EQ(raw[2], 11.25);  // s_1[0] of episode 1
  EXPECT_EQ(raw[3], -11.5);  // s_1[1]
  // discrete actions: int64 (T,)
  const hid_t act = H5Dopen2(file, "episode_1/actions", H5P_DEFAULT);
  const hid_t act_type = H5Dget_type(act);
  EXPECT_EQ(H5Tget_class(act_type), H5T_INTEGER);
  EXPECT_EQ(H5Tget_size(act_type), 8u);
  const hid_t act_space = H5Dget_space(act);
  EXPECT_EQ(H5Sget_simple_extent_ndims(act_space), 1);
  // terminations: h5py's bool (enum of int8)
  const hid_t term = H5Dopen2(file, "episode_0/terminations", H5P_DEFAULT);
  const hid_t term_type = H5Dget_type(term);
  EXPECT_EQ(H5Tget_class(term_type), H5T_ENUM);
  EXPECT_EQ(H5Tget_size(term_type), 1u);
  H5Tclose(term_type);
  H5Dclose(term);
  H5Sclose(act_space);
  H5Tclose(act_type);
  H5Dclose(act);
  H5Sclose(space);
  H5Dclose(obs);
  H5Fclose(file);
}

TEST_F(DemonstrationsTest, ContinuousActionsRoundTrip) {
  Demonstrations d = MakeDiscrete();
  d.info.action_n = 0;
  d.info.act_dim = 2;
  for (Episode& ep : d.episodes) {
    Mat a(2, ep.length());
    for (int t = 0; t < ep.length(); ++t) {
      a(0, t) = 0.1 * t - 0.3;
      a(1, t) = 1.0 / (t + 3);
    }
    ep.actions = a;
  }
  SaveDemonstrations(path_, d);
  const Demonstrations back = LoadDemonstrations(path_);
  EXPECT_EQ(back.info.action_n, 0);
  EXPECT_EQ(back.episodes[1].actions, d.episodes[1].actions);
}

TEST_F(DemonstrationsTest, MissingFile) {
  EXPECT_THAT(LoadError(), AllOf(HasSubstr(path_), HasSubstr("cannot read the file")));
}

TEST_F(DemonstrationsTest, NotHdf5) {
  { std::FILE* f = std::fopen(path_.c_str(), "w"); std::fputs("hello", f); std::fclose(f); }
  EXPECT_THAT(LoadError(), AllOf(HasSubstr(path_), HasSubstr("not an HDF5 file")));
}

TEST_F(DemonstrationsTest, TruncatedFile) {
  SaveDemonstrations(path_, MakeDiscrete());
  const auto size = std::filesystem::file_size(path_);
  std::filesystem::resize_file(path_, size / 2);
  const std::string error = LoadError();
  EXPECT_THAT(error, HasSubstr(path_));
  EXPECT_THAT(error, HasSubstr("truncated"));
}

TEST_F(DemonstrationsTest, MissingDataset) {
  SaveDemonstrations(path_, MakeDiscrete());
  const hid_t file = OpenRw();
  ASSERT_GE(H5Ldelete(file, "episode_1/observations", H5P_DEFAULT), 0);
  H5Fclose(file);
  EXPECT_THAT(LoadError(),
              AllOf(HasSubstr(path_), HasSubstr("episode_1/observations: missing dataset")));
}

TEST_F(DemonstrationsTest, MissingEpisodeGroupIsCaughtByTotals) {
  SaveDemonstrations(path_, MakeDiscrete());
  const hid_t file = OpenRw();
  ASSERT_GE(H5Ldelete(file, "episode_0", H5P_DEFAULT), 0);
  H5Fclose(file);
  EXPECT_THAT(LoadError(), AllOf(HasSubstr(path_), HasSubstr("total_episodes is 2"),
                                 HasSubstr("holds 1 episode groups")));
}

TEST_F(DemonstrationsTest, NoEpisodes) {
  SaveDemonstrations(path_, MakeDiscrete());
  const hid_t file = OpenRw();
  H5Ldelete(file, "episode_0", H5P_DEFAULT);
  H5Ldelete(file, "episode_1", H5P_DEFAULT);
  H5Fclose(file);
  EXPECT_THAT(LoadError(), HasSubstr("no 'episode_<id>' groups"));
}

TEST_F(DemonstrationsTest, ObservationsWithTRowsInsteadOfTPlusOne) {
  SaveDemonstrations(path_, MakeDiscrete());
  Replace("episode_0/observations", {3, 2});
  EXPECT_THAT(LoadError(), AllOf(HasSubstr("episode_0/observations"), HasSubstr("has shape (3, 2)"),
                                 HasSubstr("expected (4, 2)")));
}

TEST_F(DemonstrationsTest, ObservationsOfWrongWidth) {
  SaveDemonstrations(path_, MakeDiscrete());
  Replace("episode_1/observations", {5, 3});
  EXPECT_THAT(LoadError(), AllOf(HasSubstr("episode_1/observations"), HasSubstr("(5, 3)"),
                                 HasSubstr("obs_dim = 2")));
}

TEST_F(DemonstrationsTest, TerminationsOfWrongLength) {
  SaveDemonstrations(path_, MakeDiscrete());
  Replace("episode_1/terminations", {3});
  EXPECT_THAT(LoadError(), AllOf(HasSubstr("episode_1/terminations"), HasSubstr("has shape (3,)"),
                                 HasSubstr("expected (4,)")));
}

TEST_F(DemonstrationsTest, FloatDiscreteActionsRejected) {
  SaveDemonstrations(path_, MakeDiscrete());
  Replace("episode_0/actions", {3});
  EXPECT_THAT(LoadError(), AllOf(HasSubstr("episode_0/actions"), HasSubstr("must hold integers")));
}

TEST_F(DemonstrationsTest, MissingAttribute) {
  SaveDemonstrations(path_, MakeDiscrete());
  const hid_t file = OpenRw();
  ASSERT_GE(H5Adelete(file, "env_id"), 0);
  H5Fclose(file);
  EXPECT_THAT(LoadError(), AllOf(HasSubstr(path_), HasSubstr("missing attribute 'env_id'")));
}

// The fuzz harnesses' findings (fuzz/regressions/demonstrations_struct_fuzz/ keeps the files).

// Reading an attribute of three integers into one overran the reader's stack variable.
TEST_F(DemonstrationsTest, AttributeWithMoreThanOneValue) {
  SaveDemonstrations(path_, MakeDiscrete());
  const hid_t file = OpenRw();
  ASSERT_GE(H5Adelete(file, "horizon"), 0);
  const hsize_t three = 3;
  const hid_t space = H5Screate_simple(1, &three, nullptr);
  const hid_t attr = H5Acreate2(file, "horizon", H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  const int64_t values[3] = {4, 4, 4};
  ASSERT_GE(H5Awrite(attr, H5T_NATIVE_INT64, values), 0);
  H5Aclose(attr);
  H5Sclose(space);
  H5Fclose(file);
  EXPECT_THAT(LoadError(), HasSubstr("attribute 'horizon' must hold one value, not 3"));
}

// A dataset declaring 2^40 rewards without storing them: reading it would allocate 8 TiB.
TEST_F(DemonstrationsTest, HugeUnstoredExtent) {
  SaveDemonstrations(path_, MakeDiscrete());
  const hid_t file = OpenRw();
  ASSERT_GE(H5Ldelete(file, "episode_0/rewards", H5P_DEFAULT), 0);
  const hsize_t dims = hsize_t(1) << 40, chunk = 1;
  const hid_t space = H5Screate_simple(1, &dims, nullptr);
  const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(plist, 1, &chunk);
  const hid_t set =
      H5Dcreate2(file, "episode_0/rewards", H5T_IEEE_F64LE, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  ASSERT_GE(set, 0);
  H5Dclose(set);
  H5Pclose(plist);
  H5Sclose(space);
  H5Fclose(file);
  EXPECT_THAT(LoadError(), AllOf(HasSubstr("episode_0/rewards"), HasSubstr("declares 1099511627776 values"),
                                 HasSubstr("corrupt extent")));
}

// Sizes beyond int were cast silently (2^32 + 4 became 4).
TEST_F(DemonstrationsTest, AttributeOutOfIntRange) {
  SaveDemonstrations(path_, MakeDiscrete());
  const hid_t file = OpenRw();
  const hid_t attr = H5Aopen(file, "horizon", H5P_DEFAULT);
  const int64_t value = (int64_t(1) << 32) + 4;
  ASSERT_GE(H5Awrite(attr, H5T_NATIVE_INT64, &value), 0);
  H5Aclose(attr);
  H5Fclose(file);
  EXPECT_THAT(LoadError(), HasSubstr("attribute horizon = 4294967300 is out of range"));
}

// A first time step of INT64_MAX overflowed the consecutive-steps check (undefined behaviour).
TEST_F(DemonstrationsTest, TimeStepsStartingAtTheInt64Maximum) {
  Demonstrations d = MakeDiscrete();
  SaveDemonstrations(path_, d);
  const hid_t file = OpenRw();
  const hid_t set = H5Dopen2(file, "episode_0/time_steps", H5P_DEFAULT);
  std::vector<int64_t> t(4, std::numeric_limits<int64_t>::max());
  ASSERT_GE(H5Dwrite(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data()), 0);
  H5Dclose(set);
  H5Fclose(file);
  EXPECT_THAT(LoadError(), HasSubstr("beyond the horizon 4"));
}

// A string attribute that is not UTF-8 made every later JSON dump of it throw (the oracle file).
TEST_F(DemonstrationsTest, StringAttributeThatIsNotUtf8) {
  Demonstrations d = MakeDiscrete();
  d.info.env_id = "Toy\xff-v0";
  SaveDemonstrations(path_, d);
  EXPECT_THAT(LoadError(), HasSubstr("attribute 'env_id' is not valid UTF-8"));
}

TEST_F(DemonstrationsTest, TimeStepsAreOptionalWhenReading) {
  SaveDemonstrations(path_, MakeDiscrete());
  const hid_t file = OpenRw();
  ASSERT_GE(H5Ldelete(file, "episode_1/time_steps", H5P_DEFAULT), 0);
  H5Fclose(file);
  const Demonstrations back = LoadDemonstrations(path_);
  EXPECT_EQ(back.episodes[1].time_steps, (std::vector<int64_t>{0, 1, 2, 3, 4}));
}

TEST_F(DemonstrationsTest, SaveRejectsInconsistentEpisodes) {
  Demonstrations d = MakeDiscrete();
  d.episodes[1].observations.conservativeResize(2, 4);  // T rows instead of T+1
  try {
    SaveDemonstrations(path_, d);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(std::string(e.what()),
                AllOf(HasSubstr("episode_1: observations"), HasSubstr("expected (5, 2)")));
  }
  EXPECT_FALSE(std::filesystem::exists(path_));

  d = MakeDiscrete();
  d.episodes[0].terminations[0] = 1;  // ends the episode early
  EXPECT_THROW(SaveDemonstrations(path_, d), Error);
  d = MakeDiscrete();
  d.episodes[0].actions(0, 1) = 3;  // outside Discrete(3)
  EXPECT_THROW(SaveDemonstrations(path_, d), Error);
  d = MakeDiscrete();
  d.episodes[0].time_steps[2] = 7;  // not consecutive
  EXPECT_THROW(SaveDemonstrations(path_, d), Error);
  d = MakeDiscrete();
  d.episodes[1].id = 0;  // duplicate id
  EXPECT_THROW(SaveDemonstrations(path_, d), Error);
}

TEST_F(DemonstrationsTest, FailedSaveKeepsTheOldFile) {
  SaveDemonstrations(path_, MakeDiscrete());
  Demonstrations bad = MakeDiscrete();
  bad.episodes[0].rewards(0) = std::nan("");
  EXPECT_THROW(SaveDemonstrations(path_, bad), Error);
  EXPECT_EQ(LoadDemonstrations(path_).episodes[0].rewards(0), 0.125);
}

TEST_F(DemonstrationsTest, MismatchedTask) {
  const Demonstrations d = MakeDiscrete();
  EXPECT_NO_THROW(CheckDemonstrationsMatch(d, "f.h5", "Toy-v0", 2));
  try {
    CheckDemonstrationsMatch(d, "f.h5", "CartPole-v1", 4);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(std::string(e.what()),
                AllOf(HasSubstr("f.h5"), HasSubstr("'Toy-v0'"), HasSubstr("'CartPole-v1'")));
  }
  EXPECT_THROW(CheckDemonstrationsMatch(d, "f.h5", "Toy-v0", 3), Error);
}

}  // namespace
}  // namespace thor::data
