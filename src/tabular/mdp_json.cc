#include "thor/tabular/mdp_json.h"

#include <vector>

#include "thor/core/error.h"

namespace thor::tabular {

MdpWithOracle MdpFromJson(const Json& json, const std::string& where) {
  RejectUnknownKeys(json, {"discount", "costs", "transitions", "initial", "oracle"}, where);
  for (const char* key : {"discount", "costs", "transitions"})
    Require(json.contains(key), Str(where, ": missing required key '", key, "'"));
  double discount = 0.0;
  std::vector<std::vector<double>> costs;
  std::vector<std::vector<std::vector<double>>> transitions;
  std::vector<double> initial, oracle;
  ReadKey(json, "discount", &discount, where);
  ReadKey(json, "costs", &costs, where);
  ReadKey(json, "transitions", &transitions, where);
  ReadKey(json, "initial", &initial, where);
  ReadKey(json, "oracle", &oracle, where);

  // costs: S rows of A entries
  const int n = static_cast<int>(costs.size());
  Require(n >= 1, Str(where, ": 'costs' must have at least one row (state)"));
  const int num_actions = static_cast<int>(costs[0].size());
  Require(num_actions >= 1, Str(where, ": 'costs' rows must have at least one entry (action)"));
  MdpWithOracle out;
  FiniteMdp& mdp = out.mdp;
  mdp.discount = discount;
  mdp.costs.resize(n, num_actions);
  for (int s = 0; s < n; ++s) {
    Require(static_cast<int>(costs[s].size()) == num_actions,
            Str(where, ": 'costs' row ", s, " has ", costs[s].size(), " entries, expected ",
                num_actions));
    for (int a = 0; a < num_actions; ++a) mdp.costs(s, a) = costs[s][a];
  }
  // transitions: A matrices of S rows of S
  Require(static_cast<int>(transitions.size()) == num_actions,
          Str(where, ": 'transitions' has ", transitions.size(), " matrices, expected one per action (",
              num_actions, ")"));
  for (int a = 0; a < num_actions; ++a) {
    Require(static_cast<int>(transitions[a].size()) == n,
            Str(where, ": 'transitions' matrix of action ", a, " has ", transitions[a].size(),
                " rows, expected ", n));
    Mat p(n, n);
    for (int s = 0; s < n; ++s) {
      Require(static_cast<int>(transitions[a][s].size()) == n,
              Str(where, ": 'transitions' row of state ", s, ", action ", a, " has ",
                  transitions[a][s].size(), " entries, expected ", n));
      for (int t = 0; t < n; ++t) p(s, t) = transitions[a][s][t];
    }
    mdp.transitions.push_back(std::move(p));
  }
  // optional initial distribution and oracle
  if (initial.empty()) {
    mdp.initial = Vec::Constant(n, 1.0 / n);
  } else {
    Require(static_cast<int>(initial.size()) == n,
            Str(where, ": 'initial' has ", initial.size(), " entries, expected ", n));
    mdp.initial = Eigen::Map<const Vec>(initial.data(), n);
  }
  if (oracle.empty()) {
    out.oracle = Vec::Zero(n);
  } else {
    Require(static_cast<int>(oracle.size()) == n,
            Str(where, ": 'oracle' has ", oracle.size(), " entries, expected ", n));
    out.oracle = Eigen::Map<const Vec>(oracle.data(), n);
  }
  std::string error;
  if (!mdp.Validate(&error)) throw Error(Str(where, ": ", error));
  return out;
}

MdpWithOracle ReadMdpFile(const std::string& path) { return MdpFromJson(ReadJsonFile(path), path); }

}  // namespace thor::tabular
