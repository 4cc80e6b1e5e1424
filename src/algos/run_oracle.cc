#include "thor/algos/run_oracle.h"

#include <cmath>
#include <utility>

#include "thor/algos/mlp_oracle.h"
#include "thor/algos/oracle_file.h"
#include "thor/core/check.h"
#include "thor/core/error.h"
#include "thor/core/format.h"
#include "thor/envs/registry.h"

namespace thor::algos {
namespace {

// Whether an oracle fitted on task `a` may shape task `b`: the same task, or one the other's dense twin.
bool SameStates(const std::string& a, const std::string& b) {
  if (a == b) return true;
  const envs::Registry& registry = envs::BuiltinRegistry();
  return (registry.Contains(a) && registry.Spec(a).dense_twin == b) ||
         (registry.Contains(b) && registry.Spec(b).dense_twin == a);
}

}  // namespace

void RequireOracleFits(const OracleTask& fitted, const std::string& what, const std::string& env_id,
                       double discount, int horizon) {
  Require(SameStates(fitted.env_id, env_id),
          Str(what, ": fitted for task '", fitted.env_id, "', the run is on '", env_id, "'"));
  Require(std::abs(fitted.discount - discount) <= 1e-12,
          Str(what, ": fitted with discount ", FormatShort(fitted.discount), ", the run uses discount ",
              FormatShort(discount), " (refit it with --gamma ", FormatShort(discount), ")"));
  Require(fitted.horizon == horizon,
          Str(what, ": fitted for horizon H = ", fitted.horizon, ", the run has H = ", horizon));
}

RunOracle RunOracle::File(const std::string& path) {
  Require(!path.empty(), "oracle: the file's path is empty");
  OracleFile file = ReadOracleFile(path);
  RunOracle o;
  o.task_ = file.task();
  auto owned = std::make_shared<const MlpOracle>(std::move(file.oracle));
  o.oracle_ = owned.get();
  o.owned_ = std::move(owned);
  o.file_ = path;
  o.label_ = path;
  o.checksum_ = file.checksum;
  return o;
}

RunOracle RunOracle::Object(const CostToGoOracle* oracle, std::string label, std::optional<OracleTask> task,
                            std::string checksum) {
  THOR_CHECK(oracle != nullptr);
  Require(!label.empty(), "an oracle object needs a label (it names the oracle in the run's config.json)");
  RunOracle o;
  o.oracle_ = oracle;
  o.label_ = std::move(label);
  o.task_ = std::move(task);
  o.checksum_ = std::move(checksum);
  return o;
}

std::string RunOracle::Describe() const {
  if (!has_value()) return "no oracle";
  return is_file() ? Str("oracle '", file_, "'") : Str("oracle object '", label_, "'");
}

void RunOracle::RequireFits(const std::string& env_id, double discount, int horizon) const {
  if (task_) RequireOracleFits(*task_, Describe(), env_id, discount, horizon);
}

Json RunOracle::ToJson() const {
  if (!has_value()) return nullptr;
  Json j = is_file() ? Json{{"file", file_}} : Json{{"object", label_}};
  if (!checksum_.empty()) j["checksum"] = checksum_;
  if (task_) {
    j["env_id"] = task_->env_id;
    j["discount"] = task_->discount;
    j["horizon"] = task_->horizon;
  }
  return j;
}

}  // namespace thor::algos
