#include "thor/nn/optim.h"

#include <algorithm>
#include <cmath>

#include "thor/core/check.h"

namespace thor::nn {

CgSummary ConjugateGradient(const LinearOperator& apply, const Eigen::Ref<const Vec>& b, int max_iters,
                            double residual_tol, Eigen::Ref<Vec> x, CgWorkspace* ws) {
  const Index n = b.size();
  THOR_CHECK_EQ(x.size(), n);
  ws->r.resize(n);
  ws->p.resize(n);
  ws->Ap.resize(n);
  // x = 0, r = p = b
  x.setZero();
  ws->r = b;
  ws->p = b;
  double rdotr = ws->r.squaredNorm();
  CgSummary summary;
  summary.initial_residual = std::sqrt(rdotr);
  for (int i = 0; i < max_iters && rdotr >= residual_tol; ++i) {
    apply(ws->p, ws->Ap);
    const double alpha = rdotr / ws->p.dot(ws->Ap);
    x += alpha * ws->p;
    ws->r -= alpha * ws->Ap;
    const double new_rdotr = ws->r.squaredNorm();
    ws->p = ws->r + (new_rdotr / rdotr) * ws->p;
    rdotr = new_rdotr;
    summary.iterations = i + 1;
  }
  summary.final_residual = std::sqrt(rdotr);
  return summary;
}

LbfgsMemory::LbfgsMemory(int memory, Index n)
    : memory_(memory), s_(memory, Vec(n)), y_(memory, Vec(n)), rho_(memory), alpha_(memory) {
  THOR_CHECK_GT(memory, 0);
}

bool LbfgsMemory::Push(const Eigen::Ref<const Vec>& s, const Eigen::Ref<const Vec>& y) {
  // curvature test first: a refused pair must not overwrite the oldest stored one
  const double sy = s.dot(y);
  if (!(sy > 1e-12 * y.squaredNorm())) return false;
  const int m = memory_;
  s_[head_] = s;
  y_[head_] = y;
  rho_[head_] = 1.0 / sy;
  head_ = (head_ + 1) % m;
  stored_ = std::min(stored_ + 1, m);
  return true;
}

void LbfgsMemory::Direction(const Eigen::Ref<const Vec>& g, Eigen::Ref<Vec> d) {
  const int m = memory_;
  d = -g;
  // first loop, newest pair first
  for (int k = 0; k < stored_; ++k) {
    const int i = (head_ - 1 - k + m) % m;
    alpha_[i] = rho_[i] * s_[i].dot(d);
    d -= alpha_[i] * y_[i];
  }
  // initial Hessian H0 = (s'y / y'y) I from the newest pair
  if (stored_ > 0) {
    const int last = (head_ - 1 + m) % m;
    d *= s_[last].dot(y_[last]) / y_[last].squaredNorm();
  }
  // second loop, oldest pair first
  for (int k = stored_ - 1; k >= 0; --k) {
    const int i = (head_ - 1 - k + m) % m;
    const double beta = rho_[i] * y_[i].dot(d);
    d += (alpha_[i] - beta) * s_[i];
  }
}

LbfgsSummary Lbfgs(Differentiable& f, Eigen::Ref<Vec> x, const LbfgsOptions& options) {
  const Index n = x.size();
  LbfgsMemory memory(options.memory, n);
  Vec g(n), g_new(n), d(n), x_new(n), s(n), y(n);
  LbfgsSummary summary;
  double fx = f.Value(x);
  f.Gradient(g);
  summary.evaluations = 1;
  summary.gradients = 1;
  summary.initial_value = fx;
  for (int iter = 0; iter < options.max_iters; ++iter) {
    if (g.cwiseAbs().maxCoeff() <= options.grad_tol) break;
    // two-loop recursion: d = -H g
    memory.Direction(g, d);
    double slope = g.dot(d);
    if (!(slope < 0)) {  // not a descent direction: restart from steepest descent
      d = -g;
      slope = -g.squaredNorm();
      memory.Clear();
    }
    // backtracking Armijo line search; the first step is scaled to length 1
    double step = (memory.size() == 0) ? std::min(1.0, 1.0 / d.norm()) : 1.0;
    double f_new = 0;
    bool ok = false;
    for (int e = 0; e < options.max_evals_per_iter; ++e) {
      x_new = x + step * d;
      f_new = f.Value(x_new);
      ++summary.evaluations;
      if (std::isfinite(f_new) && f_new <= fx + options.armijo * step * slope) {
        ok = true;
        break;
      }
      step *= 0.5;
    }
    if (!ok) break;
    f.Gradient(g_new);
    ++summary.gradients;
    // store the correction pair when the curvature is positive
    s = x_new - x;
    y = g_new - g;
    memory.Push(s, y);
    const double f_old = fx;
    x = x_new;
    g = g_new;
    fx = f_new;
    summary.iterations = iter + 1;
    if ((f_old - fx) / std::max({std::abs(f_old), std::abs(fx), 1.0}) <= options.rel_tol) break;
  }
  summary.final_value = fx;
  return summary;
}

namespace {
// value and gradient together, the gradient kept for the Gradient call that may follow
class JointObjective final : public Differentiable {
 public:
  JointObjective(const Objective& f, Index n) : f_(f), grad_(n) {}
  double Value(const Eigen::Ref<const Vec>& x) override { return f_(x, grad_); }
  void Gradient(Eigen::Ref<Vec> grad) override { grad = grad_; }

 private:
  const Objective& f_;
  Vec grad_;
};
}  // namespace

LbfgsSummary Lbfgs(const Objective& f, Eigen::Ref<Vec> x, const LbfgsOptions& options) {
  JointObjective joint(f, x.size());
  return Lbfgs(joint, x, options);
}

LineSearchResult BacktrackingLineSearch(const std::function<double(const Eigen::Ref<const Vec>&)>& f,
                                        const Eigen::Ref<const Vec>& x, double f_x,
                                        const Eigen::Ref<const Vec>& full_step, double expected_improve_rate,
                                        int max_backtracks, double accept_ratio, Eigen::Ref<Vec> x_new) {
  LineSearchResult result;
  double frac = 1.0;
  for (int i = 0; i < max_backtracks; ++i, frac *= 0.5) {
    x_new = x + frac * full_step;
    const double f_new = f(x_new);
    ++result.evaluations;
    const double actual = f_x - f_new;
    const double expected = expected_improve_rate * frac;
    if (actual > 0 && actual / expected > accept_ratio) {
      result.accepted = true;
      result.step_fraction = frac;
      result.improvement = actual;
      result.expected = expected;
      return result;
    }
  }
  x_new = x;
  return result;
}

}  // namespace thor::nn
