// The inputs of fuzz/regressions/<harness>/ (found by the harnesses, or written by hand for defects
// found while writing them; fuzz/regressions/README.md lists them): each once crashed a loader or
// made it misbehave, and must now be refused with thor::Error, as given and as the harness also
// loads it (with its checksum fixed up). The seed corpora (fuzz/corpus/<harness>/) must
// load or be refused with thor::Error, nothing else.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "targets.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"

namespace thor::fuzz {
namespace {

struct Harness {
  const char* name;
  std::function<void(const std::string&)> load;
  // what the harness also loads: the input with its checksum fixed up ("" for none)
  std::function<std::string(const std::string&)> reseal = {};
};

const std::vector<Harness>& Harnesses() {
  static const std::vector<Harness> harnesses = {
      {"checkpoint_fuzz", LoadCheckpointBytes, ResealCheckpoint},
      {"oracle_file_fuzz", LoadOracleBytes, ResealOracle},
      {"experiment_config_fuzz", LoadExperimentConfigBytes},
      {"train_config_fuzz", LoadTrainConfigBytes},
      {"mdp_json_fuzz", LoadMdpBytes},
      {"replay_actions_fuzz", ParseActionsBytes},
      {"demonstrations_raw_fuzz", LoadDemonstrationsBytes},
      // the generator's output files, not its input bytes
      {"demonstrations_struct_fuzz", LoadDemonstrationsBytes},
  };
  return harnesses;
}

std::vector<std::string> FilesIn(const std::string& dir) {
  std::vector<std::string> files;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path().string());
  return files;
}

TEST(FuzzRegressionTest, FoundInputsAreRefusedWithAnError) {
  int inputs = 0;
  for (const Harness& h : Harnesses()) {
    for (const std::string& file : FilesIn(Str(THOR_SOURCE_DIR, "/fuzz/regressions/", h.name))) {
      ++inputs;
      const std::string bytes = ReadFile(file);
      EXPECT_THROW(h.load(bytes), Error) << file;
      const std::string resealed = h.reseal ? h.reseal(bytes) : "";
      if (!resealed.empty()) {
        EXPECT_THROW(h.load(resealed), Error) << file << " with its checksum fixed";
      }
    }
  }
  EXPECT_GT(inputs, 0) << "no regression inputs found under fuzz/regressions";
}

TEST(FuzzRegressionTest, SeedsLoadOrAreRefusedWithAnError) {
  int seeds = 0;
  for (const Harness& h : Harnesses()) {
    if (std::string(h.name) == "demonstrations_struct_fuzz") continue;  // generator bytes
    for (const std::string& file : FilesIn(Str(THOR_SOURCE_DIR, "/fuzz/corpus/", h.name))) {
      ++seeds;
      try {
        h.load(ReadFile(file));
      } catch (const Error&) {
      }
    }
  }
  EXPECT_GE(seeds, 14);
}

}  // namespace
}  // namespace thor::fuzz
