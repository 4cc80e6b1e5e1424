#include "thor/exp/iteration_cost.h"

#include <time.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "thor/algos/oracle_fit.h"
#include "thor/core/enum_names.h"
#include "thor/core/error.h"
#include "thor/core/format.h"
#include "thor/core/rng.h"
#include "thor/core/stats.h"
#include "thor/envs/registry.h"
#ifdef THOR_WITH_MUJOCO
#include "thor/envs/mujoco/bare_stepping.h"
#endif

namespace thor::exp {
namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

double CpuSeconds(clockid_t clock) {
  timespec ts;
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The fields of a PhaseCost, for the per-field median and the JSON.
template <class Self, class Field>
void PhaseFields(Self& p, Field&& field) {
  field("env_s", p.env_s);
  field("network_s", p.network_s);
  field("advantage_s", p.advantage_s);
  field("critic_s", p.critic_s);
  field("policy_s", p.policy_s);
  field("total_s", p.total_s);
  field("cpu_s", p.cpu_s);
}

Json PhaseJson(const PhaseCost& p) {
  Json j = Json::object();
  PhaseFields(p, [&](const char* key, double v) { j[key] = NumberOrNull(v); });
  return j;
}

// One search on `setting` with its oracle, timed iteration by iteration.
class TimedSearch {
 public:
  // `own_thread`: CPU time of the calling thread only (a run beside another in the same process,
  // stepping its copies in this thread), else of the process
  TimedSearch(const CostSetting& setting, bool own_thread)
      : setting_(setting), clock_(own_thread ? CLOCK_THREAD_CPUTIME_ID : CLOCK_PROCESS_CPUTIME_ID) {
    if (setting.oracle)
      oracle_ = UntrainedOracle(envs::MakeEnv(setting.config.env)->obs_dim(), setting.config.horizon,
                                setting.config.seed);
    // an untrained network costs what a fitted one does; it is fitted for no task, so none is checked
    const algos::RunOracle oracle =
        oracle_ ? algos::RunOracle::Object(oracle_.get(), "untrained network (cost only)") : algos::RunOracle();
    search_ = std::make_unique<algos::PolicySearch>(setting.config, algos::BuiltinEnvFactory(setting.config), oracle,
                                                    /*comm=*/nullptr, setting.num_threads);
  }
  // One iteration: its phases at the batch size, and its steps.
  PhaseCost Next(double* steps) {
    const double cpu0 = CpuSeconds(clock_);
    const algos::IterationStats stats = search_->Iterate(iteration_++);
    const double cpu = CpuSeconds(clock_) - cpu0;
    *steps = double(stats.steps);
    return PhaseCostOf(stats, cpu, setting_.config.timesteps_per_batch);
  }

 private:
  const CostSetting& setting_;
  clockid_t clock_;
  std::unique_ptr<algos::MlpOracle> oracle_;
  std::unique_ptr<algos::PolicySearch> search_;
  int iteration_ = 0;
};

std::string SettingName(const CostSetting& s) {
  return Printf("%s %s %s, %d cop%s on %d thread%s", s.figure.c_str(), s.label.c_str(),
                EnumName(s.config.precision), s.config.num_envs, s.config.num_envs == 1 ? "y" : "ies",
                s.num_threads, s.num_threads == 1 ? "" : "s");
}

}  // namespace

PhaseCost PhaseCostOf(const algos::IterationStats& stats, double cpu_s, int batch) {
  THOR_CHECK_GT(stats.steps, 0);
  const double scale = double(batch) / double(stats.steps);
  PhaseCost p;
  p.env_s = scale * stats.env_s;
  p.network_s = scale * (stats.rollout_s - stats.env_s);
  p.advantage_s = scale * stats.advantage_s;
  p.critic_s = scale * stats.critic_s;
  p.policy_s = scale * stats.policy_s;
  p.total_s = p.env_s + p.network_s + p.advantage_s + p.critic_s + p.policy_s;
  p.cpu_s = scale * cpu_s;
  return p;
}

PhaseCost MedianCost(const std::vector<PhaseCost>& samples) {
  PhaseCost m;
  // the same field of every sample, then its median
  PhaseFields(m, [&](const char* key, double& out) {
    std::vector<double> column;
    for (const PhaseCost& s : samples)
      PhaseFields(s, [&](const char* k, const double& v) {
        if (std::string(k) == key) column.push_back(v);
      });
    out = Median(column);
  });
  return m;
}

std::vector<CostSetting> CostSettings(const ExperimentConfig& experiment, int k,
                                      const std::vector<nn::Precision>& precisions,
                                      const std::vector<std::pair<int, int>>& threading,
                                      const ConfigOverrides<algos::PolicySearchConfig>& overrides,
                                      uint64_t seed) {
  Require(k >= 1, Str("the cost's THOR k must be >= 1, got ", k));
  Require(!precisions.empty() && !threading.empty(), "the cost needs at least one precision and one threading");
  std::vector<CostSetting> settings;
  for (size_t t = 0; t < threading.size(); ++t) {
    const auto [num_envs, num_threads] = threading[t];
    Require(num_envs >= 1 && num_threads >= 1 && num_threads <= num_envs,
            Str("threading needs 1 <= threads <= copies, got ", num_envs, " copies on ", num_threads, " threads"));
    for (nn::Precision precision : precisions) {
      for (const bool thor : {true, false}) {
        if (!thor && t > 0) continue;  // TRPO-GAE at the first threading only
        CostSetting s;
        s.figure = experiment.figure;
        s.label = thor ? Str("thor-k", k) : "trpo";
        s.oracle = thor;
        algos::PolicySearchConfig c =
            experiment.RunConfig(thor ? algos::Algo::kThor : algos::Algo::kTrpo, thor ? k : 0, int(seed));
        c.precision = precision;
        c.num_envs = num_envs;
        overrides.ApplyTo(&c, Str(s.figure, " ", s.label, " (with the overrides)"));
        s.config = algos::ResolveBuiltin(c);
        s.num_threads = num_threads;
        settings.push_back(s);
      }
    }
  }
  return settings;
}

std::unique_ptr<algos::MlpOracle> UntrainedOracle(int obs_dim, int horizon, uint64_t seed) {
  THOR_CHECK_GT(obs_dim, 0);
  nn::Mlp net(obs_dim + 1, {algos::OracleFitConfig().hidden}, /*out_dim=*/1);
  Rng rng(DeriveSeed(seed, "cost/oracle"));
  net.InitGlorot(rng, /*output_scale=*/1.0);
  Vec mean = Vec::Zero(obs_dim + 1), std = Vec::Ones(obs_dim + 1);
  std[obs_dim] = horizon;
  return std::make_unique<algos::MlpOracle>(std::move(net), mean, std, /*target_mean=*/0.0,
                                            /*target_scale=*/1.0, horizon);
}

CostMeasurement MeasureCost(const CostSetting& setting, int warmup, int repeats) {
  Require(warmup >= 0 && repeats >= 1, Str("the cost needs warmup >= 0 and repeats >= 1, got ", warmup, " and ", repeats));
  TimedSearch search(setting, /*own_thread=*/false);
  CostMeasurement m;
  m.setting = setting;
  double steps = 0;
  for (int i = 0; i < warmup; ++i) search.Next(&steps);
  for (int i = 0; i < repeats; ++i) {
    m.samples.push_back(search.Next(&steps));
    m.steps.push_back(steps);
  }
  m.median = MedianCost(m.samples);
  return m;
}

CostMeasurement MeasureSideBySide(const CostSetting& setting, int warmup, int repeats) {
  Require(warmup >= 0 && repeats >= 1, Str("the cost needs warmup >= 0 and repeats >= 1, got ", warmup, " and ", repeats));
  CostSetting second = setting;
  second.config.seed = setting.config.seed + 1;
  const CostSetting* runs[2] = {&setting, &second};
  std::vector<PhaseCost> samples[2];
  std::vector<double> steps[2];
  std::atomic<int> finished{0};
  // each run keeps iterating (untimed) until the other has its repeats too
  auto run = [&](int r) {
    THOR_CHECK_EQ(runs[r]->num_threads, 1);
    TimedSearch search(*runs[r], /*own_thread=*/true);
    double s = 0;
    for (int i = 0; i < warmup; ++i) search.Next(&s);
    bool done = false;
    while (!done || finished.load() < 2) {
      const PhaseCost p = search.Next(&s);
      if (done) continue;
      samples[r].push_back(p);
      steps[r].push_back(s);
      if (int(samples[r].size()) == repeats) {
        done = true;
        ++finished;
      }
    }
  };
  std::thread other(run, 1);
  run(0);
  other.join();
  CostMeasurement m;
  m.setting = setting;
  m.setting.label = setting.label + " x2";
  for (int r = 0; r < 2; ++r) {
    m.samples.insert(m.samples.end(), samples[r].begin(), samples[r].end());
    m.steps.insert(m.steps.end(), steps[r].begin(), steps[r].end());
  }
  m.median = MedianCost(m.samples);
  return m;
}

std::vector<std::pair<int, int>> ParseThreading(const std::string& text) {
  std::vector<std::pair<int, int>> pairs;
  size_t begin = 0;
  while (begin <= text.size()) {
    const size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    const std::string bad = Str("threading must be a comma-separated list of COPIESxTHREADS like 1x1,2x2, got '",
                                text, "' (item '", item, "')");
    const size_t x = item.find('x');
    Require(x != std::string::npos && x > 0 && x + 1 < item.size(), bad);
    int values[2] = {0, 0};
    for (int i = 0; i < 2; ++i) {
      const std::string part = i == 0 ? item.substr(0, x) : item.substr(x + 1);
      Require(part.find_first_not_of("0123456789") == std::string::npos && part.size() <= 4, bad);
      values[i] = std::stoi(part);
    }
    Require(values[0] >= 1 && values[1] >= 1 && values[1] <= values[0],
            Str(bad, ": needs 1 <= threads <= copies"));
    pairs.emplace_back(values[0], values[1]);
    begin = end + 1;
  }
  return pairs;
}

ExperimentCost MeasureExperimentCost(const ExperimentConfig& experiment, const CostOptions& options) {
  ExperimentCost cost;
  cost.figure = experiment.figure;
  cost.env = experiment.env;
  cost.horizon = experiment.EffectiveHorizon();
  cost.batch = experiment.batch;
  cost.bare_s_per_step = kNan;
  const std::vector<CostSetting> settings =
      CostSettings(experiment, options.horizon_k, options.precisions, options.threading, options.overrides);
  Require(!settings.empty(), "no cost settings");
  cost.batch = settings.front().config.timesteps_per_batch;
  // the bare stepping first, with nothing else of this process running
#ifdef THOR_WITH_MUJOCO
  if (options.bare_steps > 0 && envs::IsMujocoTask(experiment.env)) {
    const envs::BareSteppingResult bare = envs::TimeBareStepping(experiment.env, options.bare_steps);
    cost.bare_s_per_step = bare.SecondsPerStep();
    Say(options.say, Printf("%s: bare MuJoCo stepping %.0f steps/s (%lld steps, frame skip %d)",
                            experiment.figure.c_str(), 1.0 / cost.bare_s_per_step, bare.steps, bare.frame_skip));
  }
#endif
  for (const CostSetting& s : settings) {
    cost.settings.push_back(MeasureCost(s, options.warmup, options.repeats));
    const PhaseCost& p = cost.settings.back().median;
    Say(options.say, Printf("%s: %.3f s per iteration (env %.3f, network %.3f, advantages %.3f, critic %.3f, "
                            "policy %.3f; CPU %.3f)",
                            SettingName(s).c_str(), p.total_s, p.env_s, p.network_s, p.advantage_s, p.critic_s,
                            p.policy_s, p.cpu_s));
  }
  // two one-copy runs at once, per precision, with the oracle (most of a figure's runs have one)
  if (options.side_by_side) {
    for (const CostSetting& s : settings) {
      if (!s.oracle || s.config.num_envs != 1 || s.num_threads != 1) continue;
      cost.side_by_side.push_back(MeasureSideBySide(s, options.warmup, options.repeats));
      Say(options.say, Printf("%s, two runs side by side: %.3f s per iteration each",
                              SettingName(s).c_str(), cost.side_by_side.back().median.total_s));
    }
  }
  return cost;
}

const CostMeasurement* FindCost(const ExperimentCost& cost, const std::string& label, nn::Precision precision,
                                int num_envs, int num_threads) {
  for (const std::vector<CostMeasurement>* list : {&cost.settings, &cost.side_by_side})
    for (const CostMeasurement& m : *list) {
      const algos::PolicySearchConfig& c = m.setting.config;
      if (m.setting.label == label && c.precision == precision && c.num_envs == num_envs &&
          m.setting.num_threads == num_threads)
        return &m;
    }
  return nullptr;
}

PanelCoreHours CorePanelHours(const ExperimentConfig& experiment, int seeds, nn::Precision precision,
                              double thor_s_per_step, double trpo_s_per_step, double bare_s_per_step) {
  PanelCoreHours h;
  h.figure = experiment.figure;
  h.precision = precision;
  h.seeds = seeds;
  const double thor_runs = double(experiment.k_values.size()), baseline_runs = double(experiment.baselines.size());
  h.configurations = int(thor_runs + baseline_runs);
  h.learner_steps = double(seeds) * h.configurations * experiment.iterations * double(experiment.batch);
  h.expert_steps = double(experiment.oracle.expert_iterations) * experiment.oracle.expert_batch;
  // every THOR configuration's step costs thor_s_per_step, every baseline's and the expert's trpo_s_per_step
  const double runs_steps = double(seeds) * experiment.iterations * double(experiment.batch);
  h.learner_core_h = runs_steps * (thor_runs * thor_s_per_step + baseline_runs * trpo_s_per_step) / 3600.0;
  h.expert_core_h = h.expert_steps * trpo_s_per_step / 3600.0;
  h.total_core_h = h.learner_core_h + h.expert_core_h;
  h.bare_core_h = (h.learner_steps + h.expert_steps) * bare_s_per_step / 3600.0;
  h.multiple_of_bare = h.total_core_h / h.bare_core_h;
  return h;
}

namespace {

// The core-hours of one experiment in one precision from its one-copy, one-thread medians.
PanelCoreHours HoursOf(const CostReport& report, size_t e, nn::Precision precision) {
  const ExperimentCost& cost = report.experiments[e];
  const CostMeasurement* thor = nullptr;
  for (const CostMeasurement& m : cost.settings)
    if (m.setting.oracle && m.setting.config.precision == precision && m.setting.config.num_envs == 1 &&
        m.setting.num_threads == 1)
      thor = &m;
  const CostMeasurement* trpo = FindCost(cost, "trpo", precision, 1, 1);
  // CPU seconds (a core-hour is a core's time; on a shared machine the wall clock also counts the
  // others' turns), at the measured batch (the config's unless overridden), per step
  return CorePanelHours(report.configs[e], report.seeds, precision, thor ? thor->median.cpu_s / cost.batch : kNan,
                        trpo ? trpo->median.cpu_s / cost.batch : kNan, cost.bare_s_per_step);
}

std::vector<nn::Precision> PrecisionsOf(const ExperimentCost& cost) {
  std::vector<nn::Precision> out;
  for (const CostMeasurement& m : cost.settings)
    if (std::find(out.begin(), out.end(), m.setting.config.precision) == out.end())
      out.push_back(m.setting.config.precision);
  return out;
}

std::string Cell(double v, int digits) { return std::isfinite(v) ? FormatFixed(v, digits) : "-"; }

Json MeasurementJson(const CostMeasurement& m) {
  const algos::PolicySearchConfig& c = m.setting.config;
  Json j{{"label", m.setting.label},
         {"oracle", m.setting.oracle},
         {"precision", EnumName(c.precision)},
         {"num_envs", c.num_envs},
         {"num_threads", m.setting.num_threads},
         {"batch", c.timesteps_per_batch},
         {"config", c.ToJson()},
         {"median", PhaseJson(m.median)},
         {"steps", m.steps}};
  j["samples"] = Json::array();
  for (const PhaseCost& p : m.samples) j["samples"].push_back(PhaseJson(p));
  return j;
}

Json HoursJson(const PanelCoreHours& h) {
  return Json{{"figure", h.figure},
              {"precision", EnumName(h.precision)},
              {"seeds", h.seeds},
              {"configurations", h.configurations},
              {"learner_steps", h.learner_steps},
              {"expert_steps", h.expert_steps},
              {"learner_core_h", NumberOrNull(h.learner_core_h)},
              {"expert_core_h", NumberOrNull(h.expert_core_h)},
              {"total_core_h", NumberOrNull(h.total_core_h)},
              {"bare_core_h", NumberOrNull(h.bare_core_h)},
              {"multiple_of_bare", NumberOrNull(h.multiple_of_bare)}};
}

}  // namespace

Json CostReportJson(const CostReport& report) {
  THOR_CHECK_EQ(report.experiments.size(), report.configs.size());
  Json j{{"commit", report.commit}, {"command_line", report.command_line}, {"load", report.load},
         {"seeds", report.seeds},   {"warmup", report.warmup},             {"repeats", report.repeats}};
  j["experiments"] = Json::array();
  j["core_hours"] = Json::array();
  for (size_t e = 0; e < report.experiments.size(); ++e) {
    const ExperimentCost& cost = report.experiments[e];
    Json x{{"figure", cost.figure},
           {"env", cost.env},
           {"horizon", cost.horizon},
           {"batch", cost.batch},
           {"bare_s_per_step", NumberOrNull(cost.bare_s_per_step)}};
    x["experiment_config"] = report.configs[e].ToJson();
    x["settings"] = Json::array();
    for (const CostMeasurement& m : cost.settings) x["settings"].push_back(MeasurementJson(m));
    x["side_by_side"] = Json::array();
    for (const CostMeasurement& m : cost.side_by_side) x["side_by_side"].push_back(MeasurementJson(m));
    j["experiments"].push_back(x);
    for (nn::Precision p : PrecisionsOf(cost)) j["core_hours"].push_back(HoursJson(HoursOf(report, e, p)));
  }
  return j;
}

namespace {

// `j[key]`, which must be there
const Json& At(const Json& j, const char* key, const std::string& where) {
  Require(j.is_object(), Str(where, ": expected an object, got ", DumpForMessage(j)));
  const auto it = j.find(key);
  Require(it != j.end(), Str(where, ": missing key '", key, "'"));
  return *it;
}

template <class T>
T Read(const Json& j, const char* key, const std::string& where) {
  At(j, key, where);
  T out{};
  ReadKey(j, key, &out, where);
  return out;
}

const Json& ArrayAt(const Json& j, const char* key, const std::string& where) {
  const Json& a = At(j, key, where);
  Require(a.is_array(), Str(where, ": key '", key, "' must be an array, got ", DumpForMessage(a)));
  return a;
}

PhaseCost PhaseFromJson(const Json& j, const std::string& where) {
  PhaseCost p;
  PhaseFields(p, [&](const char* key, double& out) {
    const Json& v = At(j, key, where);
    out = v.is_null() ? kNan : Read<double>(j, key, where);
  });
  return p;
}

CostMeasurement MeasurementFromJson(const Json& j, const std::string& where) {
  CostMeasurement m;
  m.setting.label = Read<std::string>(j, "label", where);
  m.setting.oracle = Read<bool>(j, "oracle", where);
  // in a run file's form: measurements of earlier versions hold its (empty) "oracle" key
  m.setting.config = algos::RunConfigFromJson(At(j, "config", where), where + ": config").config;
  m.setting.num_threads = Read<int>(j, "num_threads", where);
  const Json& samples = ArrayAt(j, "samples", where);
  for (size_t i = 0; i < samples.size(); ++i) m.samples.push_back(PhaseFromJson(samples[i], Str(where, ": samples[", i, "]")));
  m.steps = Read<std::vector<double>>(j, "steps", where);
  Require(m.steps.size() == m.samples.size(),
          Str(where, ": ", m.samples.size(), " samples but ", m.steps.size(), " step counts"));
  m.median = MedianCost(m.samples);
  return m;
}

}  // namespace

CostReport CostReportFromJson(const Json& j, const std::string& where) {
  CostReport r;
  r.commit = Read<std::string>(j, "commit", where);
  r.command_line = Read<std::string>(j, "command_line", where);
  r.load = Read<std::string>(j, "load", where);
  r.seeds = Read<int>(j, "seeds", where);
  r.warmup = Read<int>(j, "warmup", where);
  r.repeats = Read<int>(j, "repeats", where);
  Require(r.seeds >= 1, Str(where, ": key 'seeds' must be >= 1, got ", r.seeds));
  const Json& experiments = ArrayAt(j, "experiments", where);
  for (size_t e = 0; e < experiments.size(); ++e) {
    const std::string at = Str(where, ": experiments[", e, "]");
    const Json& x = experiments[e];
    ExperimentCost cost;
    cost.figure = Read<std::string>(x, "figure", at);
    cost.env = Read<std::string>(x, "env", at);
    cost.horizon = Read<int>(x, "horizon", at);
    cost.batch = Read<int>(x, "batch", at);
    Require(cost.batch >= 1, Str(at, ": key 'batch' must be >= 1, got ", cost.batch));
    cost.bare_s_per_step = At(x, "bare_s_per_step", at).is_null() ? kNan : Read<double>(x, "bare_s_per_step", at);
    for (const char* list : {"settings", "side_by_side"}) {
      const Json& items = ArrayAt(x, list, at);
      std::vector<CostMeasurement>& out = std::string(list) == "settings" ? cost.settings : cost.side_by_side;
      for (size_t i = 0; i < items.size(); ++i) out.push_back(MeasurementFromJson(items[i], Str(at, ": ", list, "[", i, "]")));
    }
    for (CostMeasurement& m : cost.settings) m.setting.figure = cost.figure;
    for (CostMeasurement& m : cost.side_by_side) m.setting.figure = cost.figure;
    r.configs.push_back(ExperimentConfig::FromJson(At(x, "experiment_config", at), at + ": experiment_config"));
    r.experiments.push_back(cost);
  }
  return r;
}

CostReport MergeCostReports(const std::vector<CostReport>& reports) {
  Require(!reports.empty(), "no cost reports to merge");
  CostReport merged = reports.front();
  merged.experiments.clear();
  merged.configs.clear();
  std::vector<std::string> commits, commands, loads;
  auto add = [](std::vector<std::string>* list, const std::string& item) {
    if (!item.empty() && std::find(list->begin(), list->end(), item) == list->end()) list->push_back(item);
  };
  for (size_t i = 0; i < reports.size(); ++i) {
    const CostReport& r = reports[i];
    Require(r.seeds == merged.seeds && r.warmup == merged.warmup && r.repeats == merged.repeats,
            Str("cost report ", i + 1, " has seeds/warmup/repeats ", r.seeds, "/", r.warmup, "/", r.repeats,
                ", the first ", merged.seeds, "/", merged.warmup, "/", merged.repeats));
    add(&commits, r.commit);
    // an experiment measured in several windows (one precision each, say) becomes one
    for (size_t e = 0; e < r.experiments.size(); ++e) {
      const ExperimentCost& x = r.experiments[e];
      auto same = std::find_if(merged.experiments.begin(), merged.experiments.end(),
                               [&](const ExperimentCost& m) { return m.figure == x.figure; });
      if (same == merged.experiments.end()) {
        merged.experiments.push_back(x);
        merged.configs.push_back(r.configs[e]);
        continue;
      }
      Require(same->batch == x.batch && same->horizon == x.horizon && same->env == x.env,
              Str("cost report ", i + 1, " measured ", x.figure, " on ", x.env, " at batch ", x.batch, ", H ",
                  x.horizon, "; an earlier one on ", same->env, " at batch ", same->batch, ", H ", same->horizon));
      if (!std::isfinite(same->bare_s_per_step)) same->bare_s_per_step = x.bare_s_per_step;
      same->settings.insert(same->settings.end(), x.settings.begin(), x.settings.end());
      same->side_by_side.insert(same->side_by_side.end(), x.side_by_side.begin(), x.side_by_side.end());
    }
    commands.push_back(r.command_line);
    add(&loads, r.load);
  }
  auto join = [](const std::vector<std::string>& items, const char* separator) {
    std::string out;
    for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
    return out;
  };
  merged.commit = join(commits, " ");
  merged.command_line = join(commands, "; ");
  merged.load = join(loads, "; ");
  return merged;
}

std::string CostReportMarkdown(const CostReport& report) {
  THOR_CHECK_EQ(report.experiments.size(), report.configs.size());
  std::string md;
  md += Printf("Medians of %d timed iterations after %d warm-up iterations, seconds per iteration at the "
               "config's batch (phases scaled from the iteration's steps to the batch). network = rollout - "
               "env stepping; CPU = the process's CPU time (every thread); x bare = CPU / (batch x bare "
               "MuJoCo seconds per step): the iteration's core time over its bare stepping's.\n\n",
               report.repeats, report.warmup);
  // per experiment: every setting's phases
  for (const ExperimentCost& cost : report.experiments) {
    md += Printf("### %s: %s, batch %d, H = %d\n\n", cost.figure.c_str(), cost.env.c_str(), cost.batch, cost.horizon);
    if (std::isfinite(cost.bare_s_per_step))
      md += Printf("Bare MuJoCo stepping: %.0f steps/s on one core, %.3f s per batch.\n\n", 1.0 / cost.bare_s_per_step,
                   cost.bare_s_per_step * cost.batch);
    md += "| run | precision | copies / threads | env | network | advantages | critic | policy | total | CPU | "
          "x bare | steps/s |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    auto row = [&](const CostMeasurement& m, double runs) {
      const PhaseCost& p = m.median;
      const algos::PolicySearchConfig& c = m.setting.config;
      md += Printf("| %s | %s | %d / %d | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", m.setting.label.c_str(),
                   EnumName(c.precision), c.num_envs, m.setting.num_threads, Cell(p.env_s, 3).c_str(),
                   Cell(p.network_s, 3).c_str(), Cell(p.advantage_s, 3).c_str(), Cell(p.critic_s, 3).c_str(),
                   Cell(p.policy_s, 3).c_str(), Cell(p.total_s, 3).c_str(), Cell(p.cpu_s, 3).c_str(),
                   Cell(p.cpu_s / (cost.batch * cost.bare_s_per_step), 2).c_str(),
                   Cell(runs * cost.batch / p.total_s, 0).c_str());
    };
    for (const CostMeasurement& m : cost.settings) row(m, 1);
    for (const CostMeasurement& m : cost.side_by_side) row(m, 2);
    md += "\n";
  }
  // the threads decision: one run on two threads against two one-thread runs at once
  md += "### Two threads for one run, or two runs at a time\n\n"
        "Throughput in env steps per second of training on the whole machine (THOR with the oracle): one run "
        "with one copy on one thread, one run with two copies on two threads, and two one-copy runs side by "
        "side (their sum); the last but one column is the two runs' rate from their own threads' CPU time, "
        "what two idle cores would give them (the wall-clock columns count the other processes' turns "
        "too).\n\n"
        "| task | precision | 1 run, 1 thread | 1 run, 2 threads | 2 runs side by side | 2 runs, by CPU time | "
        "better |\n|---|---|---|---|---|---|---|\n";
  for (const ExperimentCost& cost : report.experiments) {
    for (nn::Precision p : PrecisionsOf(cost)) {
      const CostMeasurement* one = nullptr;
      const CostMeasurement* two = nullptr;
      const CostMeasurement* pair = nullptr;
      for (const CostMeasurement& m : cost.settings) {
        if (!m.setting.oracle || m.setting.config.precision != p) continue;
        if (m.setting.config.num_envs == 1 && m.setting.num_threads == 1) one = &m;
        if (m.setting.config.num_envs == 2 && m.setting.num_threads == 2) two = &m;
      }
      for (const CostMeasurement& m : cost.side_by_side)
        if (m.setting.config.precision == p) pair = &m;
      const double r1 = one ? cost.batch / one->median.total_s : kNan;
      const double r2 = two ? cost.batch / two->median.total_s : kNan;
      const double rp = pair ? 2.0 * cost.batch / pair->median.total_s : kNan;
      const double rc = pair ? 2.0 * cost.batch / pair->median.cpu_s : kNan;
      const char* better = !(std::isfinite(r2) && std::isfinite(rp)) ? "-" : (r2 > rp ? "2 threads" : "2 runs");
      md += Printf("| %s | %s | %s | %s | %s | %s | %s |\n", cost.env.c_str(), EnumName(p), Cell(r1, 0).c_str(),
                   Cell(r2, 0).c_str(), Cell(rp, 0).c_str(), Cell(rc, 0).c_str(), better);
    }
  }
  md += "\n";
  // core-hours per panel and precision
  md += Printf("### Core-hours at %d seeds\n\n"
               "Every k value of the config runs THOR with the oracle and every baseline TRPO-GAE, at the config's "
               "iterations and batch (nominal steps: iterations x batch), on one copy and one thread; the "
               "expert is one TRPO-GAE run of expert_iterations at expert_batch, costed at TRPO-GAE's seconds "
               "per step; from the medians' CPU time. floor = the same steps at the bare MuJoCo rate.\n\n"
               "| figure | precision | runs | learner steps | expert steps | learners core-h | expert core-h | "
               "total core-h | floor core-h | x floor |\n|---|---|---|---|---|---|---|---|---|---|\n",
               report.seeds);
  std::vector<nn::Precision> all;
  for (const ExperimentCost& cost : report.experiments)
    for (nn::Precision p : PrecisionsOf(cost))
      if (std::find(all.begin(), all.end(), p) == all.end()) all.push_back(p);
  for (nn::Precision p : all) {
    double total = 0, floor = 0;
    for (size_t e = 0; e < report.experiments.size(); ++e) {
      const std::vector<nn::Precision> measured = PrecisionsOf(report.experiments[e]);
      if (std::find(measured.begin(), measured.end(), p) == measured.end()) continue;
      const PanelCoreHours h = HoursOf(report, e, p);
      total += h.total_core_h;
      floor += h.bare_core_h;
      md += Printf("| %s | %s | %d x %d | %.0fM | %.1fM | %s | %s | %s | %s | %s |\n", h.figure.c_str(), EnumName(p),
                   h.configurations, h.seeds, h.learner_steps / 1e6, h.expert_steps / 1e6,
                   Cell(h.learner_core_h, 1).c_str(), Cell(h.expert_core_h, 1).c_str(),
                   Cell(h.total_core_h, 1).c_str(), Cell(h.bare_core_h, 1).c_str(),
                   Cell(h.multiple_of_bare, 2).c_str());
    }
    md += Printf("| all | %s | | | | | | **%s** | %s | %s |\n", EnumName(p), Cell(total, 1).c_str(),
                 Cell(floor, 1).c_str(), Cell(total / floor, 2).c_str());
  }
  return md;
}

}  // namespace thor::exp
