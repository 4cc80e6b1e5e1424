#include "thor/algos/oracle_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "thor/core/check.h"
#include "thor/core/error.h"
#include "thor/envs/registry.h"
#include "thor/core/rng.h"

namespace thor::algos {

bool DefaultTimeInput(const std::string& env_id) {
  const envs::Registry& registry = envs::BuiltinRegistry();
  return registry.Contains(env_id) && !registry.Spec(env_id).dense_twin.empty();
}

// ------------------------------------------------------------------------------------------------
// targets

void NStepTargets(const Eigen::Ref<const Vec>& rewards, const Eigen::Ref<const Vec>& values,
                  double discount, int lookahead, Eigen::Ref<Vec> targets) {
  const Index steps = rewards.size();
  THOR_CHECK_EQ(values.size(), steps + 1);
  THOR_CHECK_EQ(targets.size(), steps);
  THOR_CHECK_GE(lookahead, 1);
  for (Index t = 0; t < steps; ++t) {
    // window cut at the path end: m = min(n, T - t)
    const Index m = std::min<Index>(lookahead, steps - t);
    double sum = 0.0;
    double power = 1.0;
    for (Index i = 0; i < m; ++i) {
      sum += power * rewards(t + i);
      power *= discount;
    }
    targets(t) = sum + power * values(t + m);
  }
}

void DiscountedReturns(const Eigen::Ref<const Vec>& rewards, double discount, double end_value,
                       Eigen::Ref<Vec> returns) {
  const Index steps = rewards.size();
  THOR_CHECK_EQ(returns.size(), steps);
  double next = end_value;
  for (Index t = steps - 1; t >= 0; --t) {
    next = rewards(t) + discount * next;
    returns(t) = next;
  }
}

void EpisodeTargets(const data::Episode& episode, int horizon, const Eigen::Ref<const Vec>& values,
                    double discount, int lookahead, Eigen::Ref<Vec> targets) {
  const Index T = episode.length();
  THOR_CHECK_EQ(values.size(), T + 1);
  THOR_CHECK_GE(lookahead, 0);
  if (lookahead == 0) {
    DiscountedReturns(episode.rewards, discount, /*end_value=*/0.0, targets);
    return;
  }
  Vec v = values;
  // the value after step H is 0 (docs/method.md §1.2), and so is the value after a finished path
  for (Index j = 0; j <= T; ++j)
    if (episode.time_steps[j] >= horizon) v(j) = 0.0;
  if (episode.Finished(horizon)) v(T) = 0.0;
  NStepTargets(episode.rewards, v, discount, lookahead, targets);
}

std::vector<int> TdScheduleLookaheads(int max_lookahead, int stride) {
  THOR_CHECK_GE(max_lookahead, 1);
  THOR_CHECK_GE(stride, 1);
  std::vector<int> out;
  for (int n = max_lookahead; n >= 1; n -= stride) out.push_back(n);
  if (out.back() != 1) out.push_back(1);  // the last stage is TD(0)
  return out;
}

// ------------------------------------------------------------------------------------------------
// config

bool OracleFitConfig::Validate(std::string* error) const {
  if (!CheckConfigRanges(*this, error)) return false;
  if (method == OracleFitMethod::kMonteCarlo && mc_epochs < 1) {
    *error = "method mc needs mc_epochs >= 1";
    return false;
  }
  return true;
}

OracleFitConfig OracleFitConfig::FromJson(const Json& j, const std::string& where) {
  const OracleFitConfig c = ConfigFromJson<OracleFitConfig>(j, where);
  std::string error;
  // not Require(c.Validate(&error), Str(..., error)): the message could be built before Validate runs
  if (!c.Validate(&error)) throw Error(Str(where, ": ", error));
  return c;
}

// ------------------------------------------------------------------------------------------------
// accuracy

namespace {

IVec TimeSteps(const data::Episode& ep, Index count) {
  IVec t(count);
  for (Index j = 0; j < count; ++j) t(j) = static_cast<int>(ep.time_steps[j]);
  return t;
}

std::vector<int> AllEpisodes(const data::Demonstrations& demos) {
  std::vector<int> all(demos.episodes.size());
  std::iota(all.begin(), all.end(), 0);
  return all;
}

}  // namespace

Json OracleAccuracy::ToJson() const {
  Json j{{"episodes", episodes},     {"states", states},
         {"rmse", NumberOrNull(rmse)}, {"mae", NumberOrNull(mae)},
         {"r2", NumberOrNull(r2)},     {"return_mean", return_mean},
         {"return_std", return_std},   {"bin_edges", bin_edges},
         {"bin_rmse", bin_rmse},       {"bin_states", bin_states}};
  // only when some were cut, so that an oracle without coverage episodes is recorded as before
  if (cut_episodes > 0) j["cut_episodes"] = cut_episodes;
  return j;
}

OracleAccuracy EvaluateOracle(const CostToGoOracle& oracle, const data::Demonstrations& demos,
                              const std::vector<int>& which_in, double discount, int bins) {
  THOR_CHECK_GE(bins, 1);
  const std::vector<int> which = which_in.empty() ? AllEpisodes(demos) : which_in;
  const int horizon = demos.info.horizon;
  OracleAccuracy acc;
  for (int b = 0; b <= bins; ++b)
    acc.bin_edges.push_back(static_cast<int>(std::llround(double(b) * horizon / bins)));
  std::vector<double> bin_sse(bins, 0.0);
  acc.bin_states.assign(bins, 0);

  // gather MC returns and predictions of every state s_t, t < T
  std::vector<double> returns, predictions;
  std::vector<int64_t> steps;
  for (int e : which) {
    const data::Episode& ep = demos.episodes[e];
    const Index T = ep.length();
    if (!ep.Finished(horizon)) {
      ++acc.cut_episodes;
      continue;
    }
    ++acc.episodes;
    Vec g(T), v(T);
    DiscountedReturns(ep.rewards, discount, /*end_value=*/0.0, g);
    oracle.Values(ep.observations.leftCols(T), TimeSteps(ep, T), v);
    for (Index t = 0; t < T; ++t) {
      returns.push_back(g(t));
      predictions.push_back(v(t));
      steps.push_back(ep.time_steps[t]);
    }
  }
  acc.states = static_cast<int64_t>(returns.size());
  if (acc.states == 0) {
    acc.rmse = acc.mae = acc.r2 = std::numeric_limits<double>::quiet_NaN();
    return acc;
  }
  const double n = static_cast<double>(acc.states);
  double mean = 0.0;
  for (double g : returns) mean += g;
  mean /= n;
  double sse = 0.0, sae = 0.0, sst = 0.0;
  for (size_t i = 0; i < returns.size(); ++i) {
    const double err = predictions[i] - returns[i];
    sse += err * err;
    sae += std::abs(err);
    sst += (returns[i] - mean) * (returns[i] - mean);
    // bin of the step index
    int b = static_cast<int>(std::upper_bound(acc.bin_edges.begin(), acc.bin_edges.end(), steps[i]) -
                             acc.bin_edges.begin()) - 1;
    b = std::clamp(b, 0, bins - 1);
    bin_sse[b] += err * err;
    ++acc.bin_states[b];
  }
  acc.rmse = std::sqrt(sse / n);
  acc.mae = sae / n;
  acc.r2 = sst > 0 ? 1.0 - sse / sst : std::numeric_limits<double>::quiet_NaN();
  acc.return_mean = mean;
  acc.return_std = std::sqrt(sst / n);
  for (int b = 0; b < bins; ++b)
    acc.bin_rmse.push_back(acc.bin_states[b] > 0 ? std::sqrt(bin_sse[b] / acc.bin_states[b]) : 0.0);
  return acc;
}

Json OracleFitResult::ToJson() const {
  Json stage_log = Json::array();
  for (const OracleStageLog& s : stages)
    stage_log.push_back(Json{{"name", s.name},
                             {"lookahead", s.lookahead},
                             {"epochs", s.epochs},
                             {"train_loss", NumberOrNull(s.train_loss)},
                             {"holdout_rmse", NumberOrNull(s.holdout_rmse)}});
  return Json{{"train_episodes", train_episodes.size()},
              {"holdout_episodes", holdout_episodes},
              {"train_accuracy", train_accuracy.ToJson()},
              {"holdout_accuracy", holdout_accuracy.ToJson()},
              {"stages", stage_log}};
}

// ------------------------------------------------------------------------------------------------
// the fit

namespace {

// The training states of the fit, all episodes' s_0 .. s_T as columns of one feature matrix.
struct TrainingSet {
  std::vector<int> episodes;       // indices into demos.episodes
  std::vector<Index> first_col;    // column of s_0 of each episode in `features`
  Mat features;                    // standardised (obs, t), obs_dim + 1 x sum (T + 1)
  std::vector<Index> sample_cols;  // the columns of s_t, t < T: the regression samples
};

class Fitter {
 public:
  Fitter(const data::Demonstrations& demos, const OracleFitConfig& config, OracleFitResult* result)
      : demos_(demos), config_(config), result_(result) {}

  void Run(const std::function<void(const OracleStageLog&)>& progress) {
    Split();
    Prepare();
    Rng minibatch_rng(DeriveSeed(config_.seed, "oracle/minibatch"));
    nn::Adam adam(net().num_params(), config_.adam);

    // the stages of the method, in order
    std::vector<int> lookaheads;  // 0 = Monte-Carlo
    switch (config_.method) {
      case OracleFitMethod::kTdSchedule:
        if (config_.mc_epochs > 0) lookaheads.push_back(0);
        for (int n : TdScheduleLookaheads(config_.max_lookahead, config_.lookahead_stride))
          lookaheads.push_back(n);
        break;
      case OracleFitMethod::kTd0:
        lookaheads.assign(config_.td0_stages, 1);
        break;
      case OracleFitMethod::kMonteCarlo:
        lookaheads.push_back(0);
        break;
    }
    for (int n : lookaheads) {
      OracleStageLog log;
      log.lookahead = n;
      log.name = n == 0 ? "mc" : Str("td", n);
      log.epochs = n == 0 ? config_.mc_epochs : config_.td_epochs;
      // targets with f frozen at the start of the stage
      const Vec targets = n == 0 ? mc_targets_ : TdTargets(n);
      for (int epoch = 0; epoch < log.epochs; ++epoch)
        log.train_loss = Epoch(targets, &adam, &minibatch_rng);
      log.holdout_rmse = result_->holdout_episodes.empty()
                             ? std::numeric_limits<double>::quiet_NaN()
                             : EvaluateOracle(result_->oracle, demos_, result_->holdout_episodes,
                                              config_.discount, /*bins=*/1)
                                   .rmse;
      result_->stages.push_back(log);
      if (progress) progress(log);
    }
    result_->train_accuracy =
        EvaluateOracle(result_->oracle, demos_, result_->train_episodes, config_.discount);
    if (!result_->holdout_episodes.empty())
      result_->holdout_accuracy =
          EvaluateOracle(result_->oracle, demos_, result_->holdout_episodes, config_.discount);
  }

 private:
  nn::Mlp& net() { return result_->oracle.mutable_net(); }

  // hold-out split by episode, seeded
  void Split() {
    const int count = static_cast<int>(demos_.episodes.size());
    std::vector<int> order = AllEpisodes(demos_);
    Rng rng(DeriveSeed(config_.seed, "oracle/holdout"));
    for (int i = count - 1; i > 0; --i)
      std::swap(order[i], order[static_cast<int>(rng.UniformInt(static_cast<uint64_t>(i) + 1))]);
    int holdout = 0;
    if (config_.holdout_fraction > 0) {
      Require(count >= 2, Str("a held-out split needs at least 2 episodes, the demonstrations hold ",
                              count, " (set holdout_fraction = 0)"));
      holdout = std::clamp(static_cast<int>(std::lround(config_.holdout_fraction * count)), 1,
                           count - 1);
    }
    result_->holdout_episodes.assign(order.begin(), order.begin() + holdout);
    result_->train_episodes.assign(order.begin() + holdout, order.end());
    std::sort(result_->holdout_episodes.begin(), result_->holdout_episodes.end());
    std::sort(result_->train_episodes.begin(), result_->train_episodes.end());
  }

  // input standardisation, target scale, network init, feature matrix, MC targets
  void Prepare() {
    const int d = demos_.info.obs_dim;
    set_.episodes = result_->train_episodes;
    Index cols = 0;
    for (int e : set_.episodes) {
      set_.first_col.push_back(cols);
      cols += demos_.episodes[e].length() + 1;
    }
    Mat raw(d + 1, cols);
    IVec steps(cols);
    for (size_t k = 0; k < set_.episodes.size(); ++k) {
      const data::Episode& ep = demos_.episodes[set_.episodes[k]];
      const Index T = ep.length();
      raw.block(0, set_.first_col[k], d, T + 1) = ep.observations;
      for (Index j = 0; j <= T; ++j) {
        steps(set_.first_col[k] + j) = static_cast<int>(ep.time_steps[j]);
        raw(d, set_.first_col[k] + j) = double(ep.time_steps[j]);
      }
      for (Index t = 0; t < T; ++t) set_.sample_cols.push_back(set_.first_col[k] + t);
    }
    // the demonstration set's mean and std of (obs, t); a constant input keeps scale 1
    const Vec mean = raw.rowwise().mean();
    Vec std_dev = ((raw.colwise() - mean).array().square().rowwise().sum() / double(cols)).sqrt();
    for (Index i = 0; i < std_dev.size(); ++i)
      if (!(std_dev(i) > 1e-8)) std_dev(i) = 1.0;

    // Monte-Carlo returns of the training states (value 0 after the path end)
    mc_targets_.resize(static_cast<Index>(set_.sample_cols.size()));
    Index offset = 0;
    for (int e : set_.episodes) {
      const data::Episode& ep = demos_.episodes[e];
      DiscountedReturns(ep.rewards, config_.discount, /*end_value=*/0.0,
                        mc_targets_.segment(offset, ep.length()));
      offset += ep.length();
    }
    double target_mean = 0.0, target_scale = 1.0;
    if (config_.standardize_targets) {
      target_mean = mc_targets_.mean();
      const double sd = std::sqrt((mc_targets_.array() - target_mean).square().mean());
      target_scale = sd > 1e-8 ? sd : 1.0;
    }

    nn::Mlp mlp(d + 1, {config_.hidden}, /*out_dim=*/1, nn::Activation::kTanh);
    Rng init_rng(DeriveSeed(config_.seed, "oracle/init"));
    mlp.InitGlorot(init_rng, /*output_scale=*/1.0);
    result_->oracle = MlpOracle(std::move(mlp), mean, std_dev, target_mean, target_scale,
                                demos_.info.horizon, config_.time_input);
    // the oracle's own input map, so training and evaluation see the same features
    set_.features.resize(d + 1, cols);
    result_->oracle.Features(raw.topRows(d), steps, set_.features);
  }

  // n-step targets of every training sample with the current network frozen as f
  Vec TdTargets(int lookahead) {
    const MlpOracle& oracle = result_->oracle;
    const Mat out = net().Predict(set_.features);
    Vec targets(static_cast<Index>(set_.sample_cols.size()));
    Index offset = 0;
    for (size_t k = 0; k < set_.episodes.size(); ++k) {
      const data::Episode& ep = demos_.episodes[set_.episodes[k]];
      const Index T = ep.length();
      const Vec net_values = out.block(0, set_.first_col[k], 1, T + 1).transpose();
      const Vec values = oracle.target_mean() + oracle.target_scale() * net_values.array();
      EpisodeTargets(ep, oracle.horizon(), values, config_.discount, lookahead,
                     targets.segment(offset, T));
      offset += T;
    }
    return targets;
  }

  // one epoch of shuffled minibatches; returns the mean minibatch MSE (network units)
  double Epoch(const Vec& targets, nn::Adam* adam, Rng* rng) {
    const MlpOracle& oracle = result_->oracle;
    const Index n = static_cast<Index>(set_.sample_cols.size());
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), Index{0});
    for (Index i = n - 1; i > 0; --i)
      std::swap(order_[i], order_[static_cast<Index>(rng->UniformInt(static_cast<uint64_t>(i) + 1))]);
    nn::Mlp& mlp = net();
    Vec grad(mlp.num_params());
    double loss_sum = 0.0;
    int batches = 0;
    for (Index start = 0; start < n; start += config_.minibatch) {
      const Index b = std::min<Index>(config_.minibatch, n - start);
      x_.resize(mlp.in_dim(), b);
      y_.resize(1, b);
      for (Index j = 0; j < b; ++j) {
        const Index sample = order_[start + j];
        x_.col(j) = set_.features.col(set_.sample_cols[sample]);
        y_(0, j) = (targets(sample) - oracle.target_mean()) / oracle.target_scale();
      }
      // MSE + l2 * sum of squared weights
      mlp.Forward(x_, &ws_);
      const Mat residual = ws_.output() - y_;
      loss_sum += residual.squaredNorm() / double(b);
      ++batches;
      const Mat grad_out = (2.0 / double(b)) * residual;
      mlp.Backward(x_, &ws_, grad_out, grad);
      for (int l = 0; l < mlp.num_layers(); ++l) {
        const Index size = Index(mlp.sizes()[l + 1]) * mlp.sizes()[l];
        grad.segment(mlp.weight_offset(l), size) +=
            2.0 * config_.l2 * mlp.params().segment(mlp.weight_offset(l), size);
      }
      step_params_ = mlp.params();
      adam->Step(grad, step_params_);
      mlp.set_params(step_params_);
    }
    return batches ? loss_sum / batches : 0.0;
  }

  const data::Demonstrations& demos_;
  const OracleFitConfig& config_;
  OracleFitResult* result_;
  TrainingSet set_;
  Vec mc_targets_;
  std::vector<Index> order_;
  Mat x_, y_;
  Vec step_params_;
  nn::MlpWorkspace ws_;
};

}  // namespace

OracleFitResult FitOracle(const data::Demonstrations& demos, const OracleFitConfig& config,
                          const std::function<void(const OracleStageLog&)>& progress) {
  std::string error;
  const bool valid = config.Validate(&error);
  Require(valid, "oracle fit: " + error);
  Require(!demos.episodes.empty(), "oracle fit: the demonstrations hold no episodes");
  demos.Validate("(in memory)");
  OracleFitResult result;
  Fitter(demos, config, &result).Run(progress);
  return result;
}

}  // namespace thor::algos
