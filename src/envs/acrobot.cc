#include "thor/envs/acrobot.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "discrete_action.h"
#include "thor/core/check.h"

namespace thor::envs {

using internal::Float32;

// libm's pow through a volatile pointer: the compiler can neither inline it nor rewrite
// pow(x, 2.0) as x*x, whatever the flags.
static double (*volatile libm_pow)(double, double) = &::pow;

double LibmSquare(double x) {
  const double p = x * x;
  // exact residual of the rounded square (an explicit fma, not a contraction)
  const double e = std::fma(x, x, -p);
  // glibc's pow is within 0.037 ulp of the exact x^2 before its final rounding (e_pow.c: worst
  // case 0.54 ulp = 0.509 of exp + 1024 ln2 relerr_log 2^53), so when x^2 = p + e lies at least
  // 1/16 ulp from a rounding midpoint (|e| <= 7/16 ulp), pow rounds to p, as x*x does. Otherwise,
  // and for tiny, huge, non-finite or power-of-two p (whose lower neighbour is half an ulp away),
  // ask libm. The acrobot tests compare this with libm on 400k values.
  const uint64_t bits = std::bit_cast<uint64_t>(p);
  const uint64_t exponent = bits & 0x7FF0000000000000ULL;
  const uint64_t mantissa = bits & 0x000FFFFFFFFFFFFFULL;
  if (p >= 0x1p-1000 && p <= 0x1p+1000 && mantissa != 0) {
    const double ulp = std::bit_cast<double>(exponent - (uint64_t{52} << 52));
    if (std::fabs(e) <= 0.4375 * ulp) return p;
  }
  return libm_pow(x, 2.0);
}

namespace {

constexpr double kTorques[3] = {-1.0, 0.0, 1.0};

Space AcrobotObservationSpace() {
  Vec high(6);
  high << 1.0, 1.0, 1.0, 1.0, Float32(Acrobot::kMaxVel1), Float32(Acrobot::kMaxVel2);
  return Space::Box(-high, high);
}

// Gymnasium's _dsdt: derivative of (theta1, theta2, dtheta1, dtheta2) under torque `a`, transcribed
// term by term in Gymnasium's evaluation order (docs/tasks.md §4); `**2` of state values is libm pow.
// `cos2`, `sin2` are cos(s[1]) and sin(s[1]).
void Derivative(const double* s, double cos2, double sin2, double a, bool book, double* ds) {
  constexpr double m1 = Acrobot::kLinkMass1, m2 = Acrobot::kLinkMass2;
  constexpr double l1 = Acrobot::kLinkLength1;
  constexpr double lc1 = Acrobot::kLinkComPos1, lc2 = Acrobot::kLinkComPos2;
  constexpr double i1 = Acrobot::kLinkMoi, i2 = Acrobot::kLinkMoi;
  constexpr double g = Acrobot::kGravity, pi = Acrobot::kPi;
  const double theta1 = s[0], theta2 = s[1], dtheta1 = s[2], dtheta2 = s[3];

  // inertia terms d1, d2 and potential terms phi1, phi2
  const double d1 = m1 * (lc1 * lc1) + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * cos2) + i1 + i2;
  const double d2 = m2 * (lc2 * lc2 + l1 * lc2 * cos2) + i2;
  const double phi2 = m2 * lc2 * g * std::cos(theta1 + theta2 - pi / 2.0);
  const double phi1 = -m2 * l1 * lc2 * LibmSquare(dtheta2) * sin2 -
                      2 * m2 * l1 * lc2 * dtheta2 * dtheta1 * sin2 +
                      (m1 * lc1 + m2 * l1) * g * std::cos(theta1 - pi / 2) + phi2;

  // angular accelerations ("book" adds the centripetal term of link 1)
  double ddtheta2;
  if (book) {
    ddtheta2 = (a + d2 / d1 * phi1 - m2 * l1 * lc2 * LibmSquare(dtheta1) * sin2 - phi2) /
               (m2 * (lc2 * lc2) + i2 - LibmSquare(d2) / d1);
  } else {
    ddtheta2 = (a + d2 / d1 * phi1 - phi2) / (m2 * (lc2 * lc2) + i2 - LibmSquare(d2) / d1);
  }
  const double ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
  ds[0] = dtheta1;
  ds[1] = dtheta2;
  ds[2] = ddtheta1;
  ds[3] = ddtheta2;
}

// Gymnasium's wrap: repeated subtraction or addition of 2π (not fmod)
double Wrap(double x, double m, double big_m) {
  const double diff = big_m - m;
  while (x > big_m) x = x - diff;
  while (x < m) x = x + diff;
  return x;
}

double Bound(double x, double m, double big_m) { return std::min(std::max(x, m), big_m); }

}  // namespace

Acrobot::Acrobot(EnvSpec spec, AcrobotConfig config)
    : Env(std::move(spec), AcrobotObservationSpace(), Space::Discrete(3)), config_(config) {
  UpdateObservation();
}

Vec Acrobot::GetState() const { return Eigen::Map<const Vec>(state_.data(), 4); }

void Acrobot::SetState(const Eigen::Ref<const Vec>& state) {
  THOR_CHECK_EQ(state.size(), 4);
  for (int i = 0; i < 4; ++i) state_[i] = state[i];
  UpdateObservation();
}

void Acrobot::Observe(Eigen::Ref<Vec> obs) const {
  THOR_DCHECK_EQ(obs.size(), 6);
  for (int i = 0; i < 6; ++i) obs[i] = obs_[i];
}

std::vector<std::string> Acrobot::state_names() const {
  return {"theta1", "theta2", "dtheta1", "dtheta2"};
}

void Acrobot::UpdateObservation() {
  cos2_ = std::cos(state_[1]);
  sin2_ = std::sin(state_[1]);
  obs_[0] = Float32(std::cos(state_[0]));
  obs_[1] = Float32(std::sin(state_[0]));
  obs_[2] = Float32(cos2_);
  obs_[3] = Float32(sin2_);
  obs_[4] = Float32(state_[2]);
  obs_[5] = Float32(state_[3]);
}

void Acrobot::DoReset(Rng& rng) {
  // numpy uniform draws cast to float32, promoted back to float64 by the first step
  for (double& s : state_) s = Float32(rng.Uniform(-kResetBound, kResetBound));
  UpdateObservation();
}

StepResult Acrobot::DoStep(const Eigen::Ref<const Vec>& action) {
  const double torque = kTorques[internal::DiscreteAction(action, 3)];
  const bool book = config_.dynamics == AcrobotDynamics::kBook;

  // one RK4 step over t = [0, dt]; the torque is an ODE state with zero derivative, so it stays
  // `torque` in every stage (torque + dt2 * 0.0 == torque)
  constexpr double dt = kDt - 0;
  constexpr double dt2 = dt / 2.0;
  const double* y0 = state_.data();
  double k1[4], k2[4], k3[4], k4[4], y[4];
  Derivative(y0, cos2_, sin2_, torque, book, k1);  // cos/sin of the current theta2 are cached
  for (int i = 0; i < 4; ++i) y[i] = y0[i] + dt2 * k1[i];
  Derivative(y, std::cos(y[1]), std::sin(y[1]), torque, book, k2);
  for (int i = 0; i < 4; ++i) y[i] = y0[i] + dt2 * k2[i];
  Derivative(y, std::cos(y[1]), std::sin(y[1]), torque, book, k3);
  for (int i = 0; i < 4; ++i) y[i] = y0[i] + dt * k3[i];
  Derivative(y, std::cos(y[1]), std::sin(y[1]), torque, book, k4);
  for (int i = 0; i < 4; ++i) y[i] = y0[i] + dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);

  // wrap the angles, clamp the velocities
  state_[0] = Wrap(y[0], -kPi, kPi);
  state_[1] = Wrap(y[1], -kPi, kPi);
  state_[2] = Bound(y[2], -kMaxVel1, kMaxVel1);
  state_[3] = Bound(y[3], -kMaxVel2, kMaxVel2);

  // terminal test on the wrapped float64 state; shares cos(theta1) with the observation
  const double cos1 = std::cos(state_[0]);
  const double sin1 = std::sin(state_[0]);
  cos2_ = std::cos(state_[1]);
  sin2_ = std::sin(state_[1]);
  obs_ = {Float32(cos1), Float32(sin1), Float32(cos2_), Float32(sin2_), Float32(state_[2]),
          Float32(state_[3])};
  StepResult result;
  result.terminated = -cos1 - std::cos(state_[1] + state_[0]) > 1.0;
  result.reward = result.terminated ? 0.0 : -1.0;
  return result;
}

}  // namespace thor::envs
