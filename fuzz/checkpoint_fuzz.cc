// Policy checkpoints (algos/checkpoint.h) from arbitrary bytes: as given, and with the checksum fixed
// up so that mutations reach the header and payload checks behind it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  thor::fuzz::Refuse(thor::fuzz::LoadCheckpointBytes, bytes);
  thor::fuzz::Refuse(thor::fuzz::LoadCheckpointBytes, thor::fuzz::ResealCheckpoint(bytes));
  return 0;
}
