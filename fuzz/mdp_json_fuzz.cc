// Finite-MDP files of `thor theory solve --mdp FILE` (tabular/mdp_json.h) from arbitrary bytes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  thor::fuzz::Refuse(thor::fuzz::LoadMdpBytes, bytes);
  return 0;
}
