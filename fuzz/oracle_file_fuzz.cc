// Oracle files (algos/oracle_file.h) from arbitrary bytes: as given, and (for a JSON object) with the
// checksum recomputed so that mutations reach the checks behind it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  thor::fuzz::Refuse(thor::fuzz::LoadOracleBytes, bytes);
  const std::string resealed = thor::fuzz::ResealOracle(bytes);
  if (!resealed.empty()) thor::fuzz::Refuse(thor::fuzz::LoadOracleBytes, resealed);
  return 0;
}
