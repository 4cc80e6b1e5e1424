// The run config of `thor train`: a config file and `--set` values (fuzz/targets.h has the layout).
#include <cstddef>
#include <cstdint>
#include <string>

#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  thor::fuzz::Refuse(thor::fuzz::LoadTrainConfigBytes, bytes);
  return 0;
}
