// Conjugate gradient (for the TRPO step, Schulman et al. 2015 appendix C) and L-BFGS (Nocedal & Wright
// 2006, alg. 7.4/7.5, for the critic fit). Numerical outcomes are returned as logged structs.
#ifndef THOR_NN_OPTIM_H_
#define THOR_NN_OPTIM_H_

#include <functional>
#include <vector>

#include "thor/core/types.h"

namespace thor::nn {

struct CgSummary {
  int iterations = 0;            // iterations run
  double initial_residual = 0;   // |b|
  double final_residual = 0;     // |b - A x|, from the recursion
};

// Buffers of the CG loop, owned by the caller so that the loop does not allocate.
struct CgWorkspace {
  Vec r, p, Ap;
};

// Matrix-vector product y = A v, A symmetric positive definite.
using LinearOperator = std::function<void(const Eigen::Ref<const Vec>& v, Eigen::Ref<Vec> y)>;

// Solves A x = b from x = 0 with at most `max_iters` iterations, stopping when |r|^2 < residual_tol.
CgSummary ConjugateGradient(const LinearOperator& apply, const Eigen::Ref<const Vec>& b, int max_iters,
                            double residual_tol, Eigen::Ref<Vec> x, CgWorkspace* ws);

// Objective for L-BFGS: returns f(x) and writes its gradient to grad.
using Objective = std::function<double(const Eigen::Ref<const Vec>& x, Eigen::Ref<Vec> grad)>;

// An objective whose value and gradient come apart: L-BFGS takes the value at every trial point of its
// line search and the gradient only at the points it accepts. For a network's loss a rejected step then
// costs the forward pass alone, without the backward pass (about two thirds of the pair's work).
class Differentiable {
 public:
  virtual ~Differentiable() = default;
  virtual double Value(const Eigen::Ref<const Vec>& x) = 0;
  // The gradient at the x of the last Value call.
  virtual void Gradient(Eigen::Ref<Vec> grad) = 0;
};

struct LbfgsOptions {
  int max_iters = 25;         // iterations (updates of x)
  int memory = 10;            // stored correction pairs
  int max_evals_per_iter = 20;  // line-search evaluations per iteration
  double grad_tol = 1e-8;     // stop when max |g_i| <= grad_tol
  double armijo = 1e-4;       // sufficient-decrease constant c1
  double rel_tol = 0.0;       // stop when (f_old - f) / max(|f_old|, |f|, 1) <= rel_tol
};

struct LbfgsSummary {
  int iterations = 0;
  int evaluations = 0;  // values taken
  int gradients = 0;    // gradients taken: one at the start and one per accepted step
  double initial_value = 0;
  double final_value = 0;
};

// The correction pairs of L-BFGS and the two-loop recursion (Nocedal & Wright alg. 7.4): a ring buffer
// of the last `memory` pairs s = x_new - x, y = g_new - g with positive curvature.
class LbfgsMemory {
 public:
  LbfgsMemory(int memory, Index n);
  // Stores (s, y) when the curvature is positive, s'y > 1e-12 |y|^2, replacing the oldest pair when
  // full; returns whether it was stored. A rejected pair leaves the memory untouched.
  bool Push(const Eigen::Ref<const Vec>& s, const Eigen::Ref<const Vec>& y);
  // d = -H g, with H the L-BFGS inverse-Hessian approximation from H0 = (s'y / y'y) I of the newest
  // pair; d = -g when the memory is empty.
  void Direction(const Eigen::Ref<const Vec>& g, Eigen::Ref<Vec> d);
  void Clear() { stored_ = 0; }
  int size() const { return stored_; }

 private:
  int memory_;
  std::vector<Vec> s_, y_;
  std::vector<double> rho_, alpha_;
  int stored_ = 0, head_ = 0;  // number of pairs; slot of the next pair
};

// Minimises f from x (updated in place) with a backtracking Armijo line search; the first iteration
// steps 1/|g|; pairs with s'y <= 0 are skipped.
LbfgsSummary Lbfgs(Differentiable& f, Eigen::Ref<Vec> x, const LbfgsOptions& options);
// The same for an objective that gives its value and gradient together (every trial point's gradient
// is then computed and the rejected ones' dropped).
LbfgsSummary Lbfgs(const Objective& f, Eigen::Ref<Vec> x, const LbfgsOptions& options);

// Backtracking line search of the TRPO code base: tries x + frac * full_step for
// frac = 1, 1/2, ..., 1/2^(max_backtracks-1) and accepts the first with improvement > 0 and
// improvement / (expected_improve_rate * frac) > accept_ratio, where the improvement is
// f(x) - f(x + frac full_step) (f is minimised).
struct LineSearchResult {
  bool accepted = false;
  double step_fraction = 0;  // 0 when rejected
  double improvement = 0;    // f(x) - f(x_new); 0 when rejected
  double expected = 0;       // expected improvement at the accepted fraction
  int evaluations = 0;
};
LineSearchResult BacktrackingLineSearch(const std::function<double(const Eigen::Ref<const Vec>&)>& f,
                                        const Eigen::Ref<const Vec>& x, double f_x,
                                        const Eigen::Ref<const Vec>& full_step, double expected_improve_rate,
                                        int max_backtracks, double accept_ratio, Eigen::Ref<Vec> x_new);

}  // namespace thor::nn

#endif  // THOR_NN_OPTIM_H_
