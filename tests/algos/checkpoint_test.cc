#include "thor/algos/checkpoint.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "thor/core/error.h"
#include "thor/core/rng.h"

namespace thor::algos {
namespace {

using ::testing::HasSubstr;

std::string Encoded() {
  nn::Policy policy(nn::PolicyKind::kGaussian, /*obs_dim=*/3, /*action_size=*/2, {4});
  Rng rng(5);
  policy.Init(rng);
  nn::ObsFilter filter(3, /*clip=*/5.0);
  return EncodeCheckpoint(policy, filter, Json{{"env_id", "Toy-v0"}});
}

// `bytes` with its JSON header replaced by `header` and the checksum recomputed, as a fuzzer that
// fixes up the checksum (fuzz/targets.h) makes them.
std::string WithHeader(const std::string& bytes, const std::string& header) {
  uint64_t old_len = 0;
  std::memcpy(&old_len, bytes.data() + 16, 8);
  std::string out = bytes.substr(0, 16);
  const uint64_t len = header.size();
  out.append(reinterpret_cast<const char*>(&len), 8);
  out += bytes.substr(24, 8) + header + bytes.substr(32 + old_len, bytes.size() - 32 - old_len - 8);
  const uint64_t sum = HashName(out);
  out.append(reinterpret_cast<const char*>(&sum), 8);
  return out;
}

std::string DecodeError(const std::string& bytes) {
  try {
    DecodeCheckpoint(bytes, "ck.bin");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(CheckpointTest, RoundTrip) {
  const PolicyCheckpoint ck = DecodeCheckpoint(Encoded(), "ck.bin");
  EXPECT_EQ(ck.policy.obs_dim(), 3);
  EXPECT_EQ(ck.meta["env_id"], "Toy-v0");
  EXPECT_EQ(EncodeCheckpoint(ck.policy, ck.filter, ck.meta), Encoded());
}

TEST(CheckpointTest, HeaderThatDoesNotFitThePayload) {
  const std::string base = Encoded();
  const std::string fields =
      R"("kind":"gaussian","obs_dim":3,"action_size":2,"activation":"tanh","filter_dim":3,"filter_clip":5.0,"filter_count":0)";
  // a zero hidden size used to abort inside the network's constructor
  EXPECT_THAT(DecodeError(WithHeader(base, "{" + fields + R"(,"hidden":[0]})")),
              HasSubstr("hidden sizes must be > 0"));
  // huge hidden sizes used to allocate the network (2^60 parameters) before the payload check
  EXPECT_THAT(DecodeError(WithHeader(base, "{" + fields + R"(,"hidden":[1073741824,1073741824]})")),
              HasSubstr("the header's policy needs more"));
  EXPECT_THAT(DecodeError(WithHeader(base, "{" + fields + R"(,"hidden":[5]})")),
              HasSubstr("the header's policy needs 40"));
  // the payload check itself is reached by a well-formed header
  EXPECT_NO_THROW(DecodeCheckpoint(WithHeader(base, "{" + fields + R"(,"hidden":[4]})"), "ck.bin"));
}

TEST(CheckpointTest, FilterStateOutOfRange) {
  const std::string base = Encoded();
  const std::string fields =
      R"("kind":"gaussian","obs_dim":3,"action_size":2,"activation":"tanh","filter_dim":3,"hidden":[4])";
  EXPECT_THAT(DecodeError(WithHeader(base, "{" + fields + R"(,"filter_clip":5.0,"filter_count":-1})")),
              HasSubstr("out of range"));
  EXPECT_THAT(DecodeError(WithHeader(base, "{" + fields + R"(,"filter_clip":0,"filter_count":0})")),
              HasSubstr("out of range"));
}

}  // namespace
}  // namespace thor::algos
