// One run over MPI ranks (`mpirun -np N thor train`): the same progress.csv (but for time/wall_s)
// and the same final policy for N = 1, 2, 3 with the same seed and env copies, for TRPO-GAE and for
// THOR with an oracle file; only rank 0 writes the run directory; too few copies for the ranks is
// refused. Skipped, saying so, when the build has no MPI.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "testing/kill_harness.h"
#include "testing/run_cli.h"
#include "testing/run_files.h"
#include "thor/algos/mlp_oracle.h"
#include "thor/algos/oracle_file.h"
#include "thor/core/file_io.h"
#include "thor/core/rng.h"

namespace thor::algos {
namespace {

using ::testing::HasSubstr;

// `args` trained on 1, 2 and 3 ranks in <root>/n1..n3: every run's progress and policy equal rank
// count 1's.
void ExpectSameRunOnEveryRankCount(const std::string& args, const std::string& root) {
  for (int ranks = 1; ranks <= 3; ++ranks) {
    const std::string dir = Str(root, "/n", ranks);
    const testing::CliResult r = testing::RunCliOnRanks(ranks, args + " --quiet --out " + dir);
    ASSERT_EQ(r.exit_code, 0) << ranks << " ranks: " << r.err;
    // rank 0 alone reports
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  }
  const std::string one = testing::ProgressWithoutTime(root + "/n1");
  ASSERT_GT(std::count(one.begin(), one.end(), '\n'), 3);
  for (int ranks = 2; ranks <= 3; ++ranks) {
    const std::string dir = Str(root, "/n", ranks);
    EXPECT_EQ(testing::ProgressWithoutTime(dir), one) << ranks << " ranks";
    EXPECT_EQ(ReadFile(dir + "/policy.bin"), ReadFile(root + "/n1/policy.bin")) << ranks << " ranks";
    EXPECT_TRUE(FileExists(dir + "/summary.json"));
  }
}

TEST(MpiTrainTest, TrpoGaeProgressIsTheSameOnOneTwoAndThreeRanks) {
  THOR_SKIP_WITHOUT_MPI();
  const std::string root = testing::MakeTempDir("thor_mpi_trpo_");
  // 48-48 networks: their gradient sums (about 2650 doubles a copy) go along the chain of ranks, in
  // segments on three ranks; the other runs' smaller sums are gathered (CopySum)
  ExpectSameRunOnEveryRankCount(
      "train --env CartPole-v1 --algo trpo --iters 4 --batch 600 --hidden 48,48 --seed 5 --num-envs 3", root);
  std::filesystem::remove_all(root);
}

TEST(MpiTrainTest, ThorProgressIsTheSameOnOneTwoAndThreeRanks) {
  THOR_SKIP_WITHOUT_MPI();
  const std::string root = testing::MakeTempDir("thor_mpi_thor_");
  // an oracle file of CartPole's shape
  nn::Mlp net(/*in_dim=*/5, {8}, /*out_dim=*/1);
  Rng rng(3);
  net.InitGlorot(rng, 1.0);
  const MlpOracle oracle(net, Vec::Zero(5), Vec::Ones(5), /*target_mean=*/0.0, /*target_scale=*/1.0, /*horizon=*/500);
  SaveOracle(root + "/oracle.json", oracle, "CartPole-v1", 0.995, Json::object());
  ExpectSameRunOnEveryRankCount("train --env CartPole-v1 --algo thor --k 10 --oracle " + root +
                                    "/oracle.json --iters 4 --batch 600 --hidden 16,16 --seed 2 --num-envs 5",
                                root);
  std::filesystem::remove_all(root);
}

#if THOR_WITH_MUJOCO
TEST(MpiTrainTest, GaussianPolicyProgressIsTheSameOnOneTwoAndThreeRanks) {
  THOR_SKIP_WITHOUT_MPI();
  const std::string root = testing::MakeTempDir("thor_mpi_gauss_");
  ExpectSameRunOnEveryRankCount(
      "train --env InvertedPendulum-v4 --algo trpo --iters 3 --batch 500 --hidden 16,16 --seed 1 --num-envs 4",
      root);
  std::filesystem::remove_all(root);
}
#endif

// A run killed on 2 ranks resumes on 3 and then on 2 again (its state holds no rank count), and
// ends as the uninterrupted run on one rank; a finished run is left as it is on any number of ranks.
TEST(MpiTrainTest, ARunKilledOnTwoRanksResumesOnThree) {
  THOR_SKIP_WITHOUT_MPI();
  const std::string root = testing::MakeTempDir("thor_mpi_kill_");
  const std::string args = "--env CartPole-v1 --algo trpo --iters 6 --batch 600 --hidden 16,16 --seed 5 --num-envs 3";
  testing::ExpectKillsLeaveTheSameRun(args, root, /*iterations=*/6, /*kills=*/2, /*ranks=*/{2, 3});
  const testing::CliResult again = testing::RunCliOnRanks(2, "train " + args + " --quiet --out " + root + "/killed");
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(std::count(again.out.begin(), again.out.end(), '\n'), 1) << again.out;
  EXPECT_THAT(again.out, HasSubstr("holds a finished run of this config (6 iterations"));
  std::filesystem::remove_all(root);
}

TEST(MpiTrainTest, FewerEnvCopiesThanRanksIsRefused) {
  THOR_SKIP_WITHOUT_MPI();
  const std::string root = testing::MakeTempDir("thor_mpi_refuse_");
  const testing::CliResult r = testing::RunCliOnRanks(
      3, "train --env CartPole-v1 --iters 2 --batch 200 --num-envs 2 --quiet --out " + root + "/run");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("num_envs (2) is smaller than the number of ranks (3)"));
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace thor::algos
