// Experiment configs (exp/experiment_config.h, `thor sweep --config FILE`) from arbitrary bytes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  thor::fuzz::Refuse(thor::fuzz::LoadExperimentConfigBytes, bytes);
  return 0;
}
