// Actions of `thor env replay` (core/number_text.h), as a file and as an `--actions` list.
#include <cstddef>
#include <cstdint>
#include <string>

#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  thor::fuzz::Refuse(thor::fuzz::ParseActionsBytes, bytes);
  return 0;
}
