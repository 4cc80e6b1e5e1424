// Demonstration files (data/demonstrations.h), first level: arbitrary bytes as the file. Most inputs
// stop in libhdf5's own parser; demonstrations_struct_fuzz reaches the project's checks with files
// that are valid HDF5.
#include <cstddef>
#include <cstdint>
#include <string>

#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  thor::fuzz::Refuse(thor::fuzz::LoadDemonstrationsBytes, bytes);
  return 0;
}
