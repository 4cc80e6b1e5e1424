// The loaders of outside input as the fuzz harnesses call them: each takes the input's bytes, hands
// them to the project's loader the way the CLI does (as a file where the loader reads a path), and
// returns normally or throws thor::Error; anything else (another exception, a crash, a sanitizer
// report) is a defect. The harnesses (fuzz/*_fuzz.cc) and the regression test of the inputs they
// found (tests/fuzz/fuzz_regression_test.cc) share them.
#ifndef THOR_FUZZ_TARGETS_H_
#define THOR_FUZZ_TARGETS_H_

#include <string>

#include "thor/core/error.h"

namespace thor::fuzz {

// Calls `load(bytes)`; a thor::Error is the loader refusing bad input, which is fine.
template <typename Load>
void Refuse(Load load, const std::string& bytes) {
  try {
    load(bytes);
  } catch (const Error&) {
  }
}

// algos/checkpoint: DecodeCheckpoint of the bytes.
void LoadCheckpointBytes(const std::string& bytes);
// The bytes with their last 8 replaced by the checkpoint checksum of the bytes before them (for
// inputs of at least 8 bytes), so that mutated inputs pass the checksum.
std::string ResealCheckpoint(std::string bytes);

// algos/oracle_file: ReadOracleFile of the bytes as a file.
void LoadOracleBytes(const std::string& bytes);
// If the bytes are a JSON object: its compact dump with "checksum" recomputed; else "".
std::string ResealOracle(const std::string& bytes);

// exp/experiment_config: ExperimentConfig::Load of the bytes as a file.
void LoadExperimentConfigBytes(const std::string& bytes);

// `thor train --config FILE --set A ...`: the bytes are the config file, a line "%%", then one
// assignment per line (without "%%": only assignments, over the default config);
// PolicySearchConfig::FromJson of the file, then ApplyOverrides.
void LoadTrainConfigBytes(const std::string& bytes);

// tabular/mdp_json: ReadMdpFile of the bytes as a file (`thor theory solve --mdp FILE`).
void LoadMdpBytes(const std::string& bytes);

// core/number_text: the bytes as an actions file of `thor env replay --actions-file`, then as an
// `--actions` list.
void ParseActionsBytes(const std::string& bytes);

// data/demonstrations: LoadDemonstrations of the bytes as a file.
void LoadDemonstrationsBytes(const std::string& bytes);

// The per-process scratch file of a loader that reads a path, and the bytes written to it.
const std::string& ScratchPath(const char* name);
const std::string& WriteScratch(const char* name, const std::string& bytes);

}  // namespace thor::fuzz

#endif  // THOR_FUZZ_TARGETS_H_
