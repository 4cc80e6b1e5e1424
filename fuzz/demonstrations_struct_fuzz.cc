// Demonstration files (data/demonstrations.h), second level: a generator driven by the fuzzer's
// bytes writes structurally valid HDF5 files in the layout of the format with wrong shapes, dtypes,
// dataspaces, attributes and lengths, and the reader must refuse each with a thor::Error. With all
// choices 0 (e.g. an empty input) the file is a valid one, so the fuzzer starts from the reader's
// accepting path and mutates one part at a time.
#include <fuzzer/FuzzedDataProvider.h>
#include <hdf5.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "targets.h"
#include "thor/core/error.h"
#include "thor/data/demonstrations.h"

namespace {

// values that sit on the edges of the reader's checks
constexpr int64_t kEdgeValues[] = {0,  -1, 1, 2, std::numeric_limits<int32_t>::max(),
                                   int64_t(std::numeric_limits<int32_t>::max()) + 1,
                                   std::numeric_limits<int64_t>::max(), std::numeric_limits<int64_t>::min(),
                                   int64_t(1) << 40};

class Generator {
 public:
  explicit Generator(FuzzedDataProvider* in) : in_(*in) {}

  void Write(const std::string& path) {
    file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file_ < 0) std::abort();
    // the plan of a valid file, which the choices below break one part at a time
    const int64_t obs_dim = 1 + in_.ConsumeIntegralInRange<int>(0, 2);
    const bool discrete = !in_.ConsumeBool();
    const int64_t act_dim = discrete ? 1 : 1 + in_.ConsumeIntegralInRange<int>(0, 1);
    const int64_t horizon = 6;
    const int episodes = 1 + in_.ConsumeIntegralInRange<int>(0, 2);
    std::vector<int64_t> lengths;
    int64_t total = 0;
    for (int e = 0; e < episodes; ++e) {
      lengths.push_back(1 + in_.ConsumeIntegralInRange<int>(0, 4));
      total += lengths.back();
    }
    StringAttribute(file_, "format", "thor-demonstrations");
    IntAttribute(file_, "format_version", 1);
    StringAttribute(file_, "env_id", "Toy-v0");
    IntAttribute(file_, "horizon", horizon);
    IntAttribute(file_, "obs_dim", obs_dim);
    IntAttribute(file_, "act_dim", act_dim);
    IntAttribute(file_, "action_n", discrete ? 3 : 0);
    IntAttribute(file_, "total_steps", total);
    IntAttribute(file_, "total_episodes", episodes);
    StringAttribute(file_, "producer", "{}");
    for (int e = 0; e < episodes; ++e) Episode(e, lengths[e], obs_dim, act_dim, discrete);
    H5Fclose(file_);
  }

 private:
  // an episode group holding T = `steps` steps, or something else under its name
  void Episode(int e, int64_t steps, int64_t obs_dim, int64_t act_dim, bool discrete) {
    std::string name = "episode_" + std::to_string(e);
    switch (in_.ConsumeIntegralInRange<int>(0, 7)) {
      case 1: name = "episode_"; break;
      case 2: name = "episode_x" + std::to_string(e); break;
      case 3: name = "episode_99999999999999999999"; break;
      case 4: name = "episode_" + std::to_string(e % 2); break;  // may repeat an id
      case 5: {  // a dataset where a group belongs
        Dataset(file_, name.c_str(), H5T_NATIVE_DOUBLE, {steps}, /*kind=*/0);
        return;
      }
      case 6: {  // a dangling soft link
        H5Lcreate_soft("/nowhere", file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
        return;
      }
      default: break;
    }
    const hid_t group = H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (group < 0) return;  // e.g. a repeated name
    IntAttribute(group, "id", e);
    IntAttribute(group, "total_steps", steps);
    IntAttribute(group, "seed", e);
    const int64_t t = steps;
    Data(group, "observations", H5T_NATIVE_DOUBLE, {t + 1, obs_dim});
    Data(group, "actions", discrete ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE,
         act_dim == 1 && discrete ? std::vector<int64_t>{t} : std::vector<int64_t>{t, act_dim});
    Data(group, "rewards", H5T_NATIVE_DOUBLE, {t});
    Data(group, "terminations", H5T_NATIVE_INT8, {t}, /*flags=*/true);
    Data(group, "truncations", H5T_NATIVE_INT8, {t}, /*flags=*/true);
    Data(group, "time_steps", H5T_NATIVE_INT64, {t + 1}, /*flags=*/false, /*counter=*/true);
    H5Gclose(group);
  }

  // A dataset as the plan has it (choice 0) or broken: missing, rank, length, dtype, dataspace,
  // a huge unallocated extent, or arbitrary contents.
  void Data(hid_t loc, const char* name, hid_t type, std::vector<int64_t> dims, bool flags = false,
            bool counter = false) {
    int kind = flags ? 1 : counter ? 2 : 0;  // contents: numbers, 0/1 flags, 0, 1, 2, ...
    switch (in_.ConsumeIntegralInRange<int>(0, 11)) {
      case 1: return;                                   // missing
      case 2: dims.push_back(1 + in_.ConsumeIntegralInRange<int>(0, 2)); break;  // rank + 1
      case 3: if (!dims.empty()) dims.pop_back(); break;                          // rank - 1
      case 4: dims[0] += in_.ConsumeBool() ? 1 : -1; break;                       // length +- 1
      case 5: type = PickType(); break;                                           // dtype
      case 6: kind = 3; break;                                                    // fuzzer's bytes
      case 7: kind = 4; break;                                                    // scalar space
      case 8: kind = 5; break;                                                    // null space
      case 9: dims[0] = int64_t(1) << in_.ConsumeIntegralInRange<int>(20, 40); kind = 6; break;
      case 10: kind = 7; break;                                                   // an edge value
      case 11: {  // a group instead of a dataset
        const hid_t g = H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (g >= 0) H5Gclose(g);
        return;
      }
      default: break;
    }
    Dataset(loc, name, type, dims, kind);
  }

  hid_t PickType() {
    switch (in_.ConsumeIntegralInRange<int>(0, 6)) {
      case 0: return H5T_NATIVE_FLOAT;
      case 1: return H5T_NATIVE_INT8;
      case 2: return H5T_NATIVE_UINT64;
      case 3: return H5T_C_S1;     // fixed 1-byte strings
      case 4: return H5T_STD_B8LE; // bitfield
      case 5: return H5T_NATIVE_INT16;
      default: return H5T_IEEE_F64BE;
    }
  }

  void Dataset(hid_t loc, const char* name, hid_t type, const std::vector<int64_t>& dims_in, int kind) {
    std::vector<hsize_t> dims;
    for (int64_t d : dims_in) dims.push_back(static_cast<hsize_t>(d < 0 ? 0 : d));
    hid_t space = kind == 4   ? H5Screate(H5S_SCALAR)
                  : kind == 5 ? H5Screate(H5S_NULL)
                              : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    if (space < 0) return;
    hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    if (kind == 6) {  // chunked and never written: the file stays small, reading yields fill values
      std::vector<hsize_t> chunk(dims.size(), 1);
      H5Pset_chunk(plist, static_cast<int>(chunk.size()), chunk.data());
    }
    const hid_t set = H5Dcreate2(loc, name, type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
    H5Pclose(plist);
    if (set >= 0 && kind != 5 && kind != 6) {
      const hssize_t n = H5Sget_simple_extent_npoints(space);
      const size_t size = H5Tget_size(type);
      std::vector<uint8_t> bytes(static_cast<size_t>(n) * size);
      if (kind == 3) {
        const std::vector<uint8_t> given = in_.ConsumeBytes<uint8_t>(bytes.size());
        std::copy(given.begin(), given.end(), bytes.begin());
      } else {
        Fill(type, kind, &bytes);
      }
      H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
    }
    if (set >= 0) H5Dclose(set);
    H5Sclose(space);
  }

  // valid contents of the plan's types; other types get zeros
  void Fill(hid_t type, int kind, std::vector<uint8_t>* bytes) {
    const size_t size = H5Tget_size(type);
    const size_t n = size == 0 ? 0 : bytes->size() / size;
    const int64_t edge = kEdgeValues[in_.ConsumeIntegralInRange<size_t>(0, std::size(kEdgeValues) - 1)];
    for (size_t i = 0; i < n; ++i) {
      uint8_t* at = bytes->data() + i * size;
      if (H5Tequal(type, H5T_NATIVE_DOUBLE) > 0) {
        const double v = kind == 7 ? static_cast<double>(edge) : 0.25 * static_cast<double>(i % 3);
        std::memcpy(at, &v, sizeof(v));
      } else if (H5Tequal(type, H5T_NATIVE_INT64) > 0) {
        const int64_t v = kind == 7 ? edge : kind == 2 ? static_cast<int64_t>(i) : static_cast<int64_t>(i % 3);
        std::memcpy(at, &v, sizeof(v));
      } else if (H5Tequal(type, H5T_NATIVE_INT8) > 0) {
        // flags: 0 except the last, which ends the episode
        *at = kind == 7 ? static_cast<uint8_t>(edge) : static_cast<uint8_t>(i + 1 == n);
      }
    }
  }

  // an integer attribute as planned, or missing, or of another type, dataspace or value
  void IntAttribute(hid_t loc, const char* name, int64_t value) {
    switch (in_.ConsumeIntegralInRange<int>(0, 7)) {
      case 1: return;
      case 2: {  // an array of three
        const int64_t values[3] = {value, value, value};
        Attribute(loc, name, H5T_NATIVE_INT64, 3, values);
        return;
      }
      case 3: {
        const double v = static_cast<double>(value);
        Attribute(loc, name, H5T_NATIVE_DOUBLE, 0, &v);
        return;
      }
      case 4: StringAttribute(loc, name, std::to_string(value)); return;
      case 5: value = kEdgeValues[in_.ConsumeIntegralInRange<size_t>(0, std::size(kEdgeValues) - 1)]; break;
      case 6: {
        const uint64_t v = std::numeric_limits<uint64_t>::max() - static_cast<uint64_t>(value);
        Attribute(loc, name, H5T_NATIVE_UINT64, 0, &v);
        return;
      }
      case 7: {
        const int8_t v = static_cast<int8_t>(value);
        Attribute(loc, name, H5T_NATIVE_INT8, 0, &v);
        return;
      }
      default: break;
    }
    Attribute(loc, name, H5T_NATIVE_INT64, 0, &value);
  }

  // a string attribute (variable length, as h5py writes), or fixed length, an array, an integer
  void StringAttribute(hid_t loc, const char* name, std::string value) {
    const int choice = in_.ConsumeIntegralInRange<int>(0, 6);
    if (choice == 1) return;
    if (choice == 2) {
      const int64_t v = 7;
      Attribute(loc, name, H5T_NATIVE_INT64, 0, &v);
      return;
    }
    if (choice == 3) value = in_.ConsumeRandomLengthString(64);
    const hid_t type = H5Tcopy(H5T_C_S1);
    if (choice == 4 || choice == 5) {  // fixed length, scalar or an array of two
      H5Tset_size(type, value.size() + 1);
      std::string two = value + '\0' + value + '\0';
      Attribute(loc, name, type, choice == 5 ? 2 : 0, two.data());
    } else if (choice == 6) {  // variable length, an array of two
      H5Tset_size(type, H5T_VARIABLE);
      const char* texts[2] = {value.c_str(), value.c_str()};
      Attribute(loc, name, type, 2, texts);
    } else {
      H5Tset_size(type, H5T_VARIABLE);
      const char* text = value.c_str();
      Attribute(loc, name, type, 0, &text);
    }
    H5Tclose(type);
  }

  // an attribute of `count` elements (0: scalar dataspace)
  static void Attribute(hid_t loc, const char* name, hid_t type, hsize_t count, const void* data) {
    const hid_t space = count == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr);
    const hid_t attr = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    if (attr >= 0) {
      H5Awrite(attr, type, data);
      H5Aclose(attr);
    }
    H5Sclose(space);
  }

  FuzzedDataProvider& in_;
  hid_t file_ = -1;
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the generator's own failures are expected
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  const std::string& path = thor::fuzz::ScratchPath("demonstrations_struct");
  Generator(&in).Write(path);
  thor::fuzz::Refuse(thor::data::LoadDemonstrations, path);
  return 0;
}
