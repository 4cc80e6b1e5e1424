#include "thor/algos/checkpoint.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "testing/run_cli.h"
#include "thor/core/error.h"
#include "thor/core/file_io.h"
#include "thor/core/rng.h"

namespace thor::algos {
namespace {

// The message DecodeCheckpoint throws for `bytes`, or "no error".
std::string DecodeError(const std::string& bytes) {
  try {
    DecodeCheckpoint(bytes, "f.bin");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

uint64_t ReadU64(const std::string& bytes, size_t at) {
  uint64_t v;
  std::memcpy(&v, bytes.data() + at, 8);
  return v;
}

// `bytes` with its JSON header replaced by `header` (lengths and checksum rewritten to match), so that
// only the header's consistency checks can refuse it.
std::string WithHeader(const std::string& bytes, const Json& header) {
  const uint64_t old_len = ReadU64(bytes, 16);
  const std::string text = header.dump();
  std::string out = bytes.substr(0, 16);
  const uint64_t len = text.size();
  out.append(reinterpret_cast<const char*>(&len), 8);
  out += bytes.substr(24, 8);
  out += text;
  out += bytes.substr(32 + old_len, bytes.size() - 8 - (32 + old_len));
  const uint64_t sum = HashName(out);
  out.append(reinterpret_cast<const char*>(&sum), 8);
  return out;
}

nn::ObsFilter SomeFilter(int dim, Rng& rng, double clip = 5.0) {
  nn::ObsFilter filter(dim, clip);
  Mat x(dim, 4);
  for (Index i = 0; i < x.size(); ++i) x.data()[i] = rng.Normal();
  filter.Update(x);
  return filter;
}

TEST(CheckpointTest, RoundTripsAndDetectsTruncationAndCorruption) {
  Rng rng(4);
  nn::Policy policy(nn::PolicyKind::kGaussian, 3, 2, {5}, nn::Activation::kTanh, -0.5);
  policy.Init(rng, 0.1);
  nn::ObsFilter filter(3);
  Mat x(3, 4);
  for (Index i = 0; i < x.size(); ++i) x.data()[i] = rng.Normal();
  filter.Update(x);
  const std::string bytes = EncodeCheckpoint(policy, filter, {{"env", "X"}});
  const PolicyCheckpoint back = DecodeCheckpoint(bytes, "mem");
  EXPECT_TRUE(back.policy.GetParams() == policy.GetParams());
  EXPECT_EQ(back.policy.kind(), nn::PolicyKind::kGaussian);
  EXPECT_EQ(back.filter.count(), 4);
  EXPECT_TRUE(back.filter.mean() == filter.mean());
  EXPECT_TRUE(back.filter.m2() == filter.m2());
  EXPECT_EQ(back.meta["env"], "X");
  EXPECT_EQ(back.policy.net().precision(), nn::Precision::kFloat64);
  nn::Policy f32 = policy;
  f32.set_precision(nn::Precision::kFloat32);
  EXPECT_EQ(DecodeCheckpoint(EncodeCheckpoint(f32, filter, {}), "mem").policy.net().precision(),
            nn::Precision::kFloat32);
  auto message = [](const std::string& b) {
    try {
      DecodeCheckpoint(b, "f.bin");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(bytes.substr(0, bytes.size() - 9)).find("truncated"), std::string::npos);
  EXPECT_NE(message(bytes.substr(0, 10)).find("truncated"), std::string::npos);
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  EXPECT_NE(message(flipped).find("checksum"), std::string::npos);
  std::string bad_magic = bytes;
  bad_magic[0] = 'X';
  EXPECT_NE(message(bad_magic).find("magic"), std::string::npos);
  std::string version = bytes;
  version[8] = 9;
  EXPECT_NE(message(version).find("version 9"), std::string::npos);
  EXPECT_NE(message(bytes + "x").find("trailing"), std::string::npos);
}

TEST(CheckpointTest, LayoutIsTheDocumentedOne) {
  Rng rng(5);
  nn::Policy policy(nn::PolicyKind::kCategorical, 2, 3, {4}, nn::Activation::kRelu);
  policy.Init(rng, 1.0);
  const nn::ObsFilter filter = SomeFilter(2, rng);
  const std::string bytes = EncodeCheckpoint(policy, filter, {{"iteration", 7}});
  EXPECT_EQ(bytes.substr(0, 8), std::string("THORPOL\0", 8));
  uint32_t version, reserved;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&reserved, bytes.data() + 12, 4);
  EXPECT_EQ(version, kCheckpointVersion);
  EXPECT_EQ(reserved, 0u);
  const uint64_t header_len = ReadU64(bytes, 16), payload = ReadU64(bytes, 24);
  EXPECT_EQ(payload, uint64_t(policy.num_params() + 4));  // parameters, filter mean, filter m2
  EXPECT_EQ(bytes.size(), 32 + header_len + 8 * payload + 8);
  const Json header = Json::parse(bytes.substr(32, header_len));
  EXPECT_EQ(header["kind"], "categorical");
  EXPECT_EQ(header["activation"], "relu");
  EXPECT_EQ(header["hidden"], Json::array({4}));
  EXPECT_EQ(header["filter_count"], 4);
  EXPECT_EQ(header["meta"]["iteration"], 7);
  // the payload: the parameters in order, then the filter's mean and m2
  double first, mean0;
  std::memcpy(&first, bytes.data() + 32 + header_len, 8);
  std::memcpy(&mean0, bytes.data() + 32 + header_len + 8 * policy.num_params(), 8);
  EXPECT_EQ(first, policy.GetParams()[0]);
  EXPECT_EQ(mean0, filter.mean()[0]);
  EXPECT_EQ(ReadU64(bytes, bytes.size() - 8), HashName(std::string_view(bytes.data(), bytes.size() - 8)));
}

TEST(CheckpointTest, ADecodedPolicyActsAsTheSavedOne) {
  Rng rng(6);
  nn::Policy policy(nn::PolicyKind::kCategorical, 3, 4, {6, 5}, nn::Activation::kRelu);
  policy.Init(rng, 0.1);
  const nn::ObsFilter filter = SomeFilter(3, rng, /*clip=*/2.5);
  const PolicyCheckpoint back = DecodeCheckpoint(EncodeCheckpoint(policy, filter, Json::object()), "mem");
  EXPECT_EQ(back.policy.kind(), nn::PolicyKind::kCategorical);
  EXPECT_EQ(back.policy.net().activation(), nn::Activation::kRelu);
  EXPECT_EQ(back.policy.net().hidden(), (std::vector<int>{6, 5}));
  EXPECT_EQ(back.filter.clip(), 2.5);
  EXPECT_TRUE(back.meta.is_object() && back.meta.empty());
  Mat obs(3, 9), a(3, 9), b(3, 9);
  for (Index i = 0; i < obs.size(); ++i) obs.data()[i] = 3.0 * rng.Normal();
  filter.Apply(obs, a);
  back.filter.Apply(obs, b);
  EXPECT_EQ(a, b);
  EXPECT_GT(a.cwiseAbs().maxCoeff(), 2.4);  // the clip is exercised
  nn::PolicyWorkspace ws_a, ws_b;
  policy.Forward(a, &ws_a);
  back.policy.Forward(b, &ws_b);
  EXPECT_EQ(ws_a.dist, ws_b.dist);
}

TEST(CheckpointTest, FilesRoundTripAndErrorsNameThePath) {
  Rng rng(7);
  nn::Policy policy(nn::PolicyKind::kGaussian, 2, 1, {3});
  policy.Init(rng, 0.1);
  const nn::ObsFilter filter = SomeFilter(2, rng);
  const std::string dir = testing::MakeTempDir("thor_ckpt_");
  const std::string path = dir + "/policy.bin";
  SaveCheckpoint(path, policy, filter, {{"env", "Y"}});
  EXPECT_EQ(ReadFile(path), EncodeCheckpoint(policy, filter, {{"env", "Y"}}));
  const PolicyCheckpoint back = LoadCheckpoint(path);
  EXPECT_EQ(back.policy.GetParams(), policy.GetParams());
  EXPECT_EQ(back.meta["env"], "Y");
  // a damaged file names itself
  const std::string bytes = ReadFile(path);
  WriteFileAtomic(path, bytes.substr(0, bytes.size() - 1));
  try {
    LoadCheckpoint(path);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": truncated checkpoint"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadCheckpoint(dir + "/none.bin"), Error);
  std::filesystem::remove_all(dir);
}

// A small Gaussian policy's checkpoint, and the message for it with one header key changed.
class HeaderEdit {
 public:
  HeaderEdit() {
    Rng rng(8);
    nn::Policy policy(nn::PolicyKind::kGaussian, 2, 2, {3});
    policy.Init(rng, 0.1);
    bytes_ = EncodeCheckpoint(policy, SomeFilter(2, rng), {});
    header_ = Json::parse(bytes_.substr(32, ReadU64(bytes_, 16)));
  }
  std::string With(const char* key, const Json& value) const {
    Json h = header_;
    h[key] = value;
    return DecodeError(WithHeader(bytes_, h));
  }
  const std::string& bytes() const { return bytes_; }
  const Json& header() const { return header_; }

 private:
  std::string bytes_;
  Json header_;
};

TEST(CheckpointTest, InconsistentHeadersAreRefused) {
  const HeaderEdit edit;
  const std::string& bytes = edit.bytes();
  // the rewritten file itself is valid, so each refusal below is the header's
  EXPECT_EQ(DecodeError(WithHeader(bytes, edit.header())), "no error");
  auto with = [&](const char* key, const Json& value) { return edit.With(key, value); };
  EXPECT_NE(with("kind", "beta").find("f.bin: unknown policy kind 'beta'"), std::string::npos);
  EXPECT_NE(with("filter_dim", 3).find("inconsistent dimensions"), std::string::npos);
  EXPECT_NE(with("precision", "float16").find("precision must be 'float64' or 'float32', got 'float16'"),
            std::string::npos);
  EXPECT_NE(with("hidden", Json::array({4})).find("payload holds"), std::string::npos);
  EXPECT_NE(with("obs_dim", "two").find("f.bin"), std::string::npos);
  std::string broken = bytes;
  broken[32] = '[';  // the JSON header itself, checksum fixed
  broken = broken.substr(0, broken.size() - 8);
  const uint64_t sum = HashName(broken);
  broken.append(reinterpret_cast<const char*>(&sum), 8);
  EXPECT_NE(DecodeError(broken).find("corrupt checkpoint header"), std::string::npos);
}

// Found while writing fuzz/checkpoint_fuzz.cc (fuzz/regressions/checkpoint_fuzz/ keeps the files).
TEST(CheckpointTest, HostileHeadersAreRefusedBeforeAllocating) {
  const HeaderEdit edit;
  auto with = [&](const char* key, const Json& value) { return edit.With(key, value); };
  // a hidden size 0 aborted in the network's constructor
  EXPECT_NE(with("hidden", Json::array({0})).find("hidden sizes must be > 0"), std::string::npos);
  // huge sizes allocated the network (2^60 parameters) before the payload check
  EXPECT_NE(with("hidden", Json::array({1073741824, 1073741824})).find("the header's policy needs more"),
            std::string::npos);
  // a float out of int's range went through a plain cast: undefined behaviour
  EXPECT_NE(with("obs_dim", 1e300).find("not an integer in range"), std::string::npos);
  EXPECT_NE(with("filter_count", -1).find("out of range"), std::string::npos);
  EXPECT_NE(with("filter_clip", 0).find("out of range"), std::string::npos);
}

}  // namespace
}  // namespace thor::algos
