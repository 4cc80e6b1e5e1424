#include "thor/exp/oracle_discounts.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "thor/core/error.h"
#include "thor/exp/sweep.h"

namespace thor::exp {

std::string DiscountTag(double discount) {
  // the fewest significant digits that read back as the same double, so that 0.999 is "0.999"
  char text[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof(text), "%.*g", digits, discount);
    if (std::strtod(text, nullptr) == discount) break;
  }
  return text;
}

std::string DiscountOracleFile(const std::string& dir, double discount) {
  return Str(dir, "/oracle_gamma", DiscountTag(discount), ".json");
}

std::string DiscountOracleStamp(const std::string& dir, double discount) {
  return Str(dir, "/oracle_gamma", DiscountTag(discount), ".stamp.json");
}

const DiscountOracle& OracleForDiscount(const std::vector<DiscountOracle>& oracles, double discount,
                                        const std::string& who) {
  for (const DiscountOracle& o : oracles)
    if (o.discount == discount) return o;
  std::string there;
  for (const DiscountOracle& o : oracles) there += (there.empty() ? "" : ", ") + DiscountTag(o.discount);
  throw Error(Str(who, ": the THOR runs use discount ", DiscountTag(discount), ", and no oracle is fitted at it (",
                  oracles.empty() ? std::string("none is") : "oracle.discounts: " + there,
                  "): add it to oracle.discounts"));
}

std::string OracleFileOfSweep(const std::string& oracle_dir, const std::string& sweep_dir) {
  try {
    for (const RunSpec& run : ReadPlan(sweep_dir))
      if (!run.oracle_file.empty())
        return (std::filesystem::path(oracle_dir) / std::filesystem::path(run.oracle_file).filename()).string();
  } catch (const Error&) {  // no plan (yet): the pipeline's default file
  }
  return oracle_dir + "/oracle.json";
}

bool ValidateDiscounts(const std::vector<double>& discounts, std::string* error) {
  for (size_t i = 0; i < discounts.size(); ++i) {
    if (!(discounts[i] > 0 && discounts[i] <= 1)) {
      *error = Str("discounts: ", discounts[i], " is outside (0, 1]");
      return false;
    }
    if (std::find(discounts.begin(), discounts.begin() + long(i), discounts[i]) != discounts.begin() + long(i)) {
      *error = Str("discounts: ", DiscountTag(discounts[i]), " is listed twice");
      return false;
    }
  }
  return true;
}

}  // namespace thor::exp
