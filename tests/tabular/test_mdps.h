// Small MDPs with values worked out by hand, shared by the tabular tests.
#ifndef THOR_TESTS_TABULAR_TEST_MDPS_H_
#define THOR_TESTS_TABULAR_TEST_MDPS_H_

#include "thor/tabular/finite_mdp.h"

namespace thor::tabular::testing {

// Two states, gamma = 0.9, start in s0.
//   s0: a0 stays (cost 1), a1 goes to s1 (cost 2);   s1: a0 stays (cost 0), a1 goes to s0 (cost 0).
// V* = [2, 0], pi* = [a1, a0]; Q* = [[2.8, 2], [0, 1.8]].
inline FiniteMdp TwoStateMdp() {
  FiniteMdp mdp;
  mdp.discount = 0.9;
  mdp.transitions.assign(2, Mat::Zero(2, 2));
  mdp.transitions[0] << 1, 0, 0, 1;
  mdp.transitions[1] << 0, 1, 1, 0;
  mdp.costs.resize(2, 2);
  mdp.costs << 1, 2, 0, 0;
  mdp.initial.resize(2);
  mdp.initial << 1, 0;
  return mdp;
}

// Three states, gamma = 0.5, start in s0.
//   s0: a0 -> s1 or s2 with 1/2 each (cost 1), a1 stays (cost 0.5);
//   s1 absorbing, cost 0;  s2 absorbing, cost 1 (both actions alike).
// V* = [1, 0, 2] (pi*(s0) = a1: 0.5 / (1 - 0.5)); Q*(s0, .) = [1 + 0.5 * 1, 0.5 + 0.5 * 1] = [1.5, 1].
inline FiniteMdp ThreeStateMdp() {
  FiniteMdp mdp;
  mdp.discount = 0.5;
  mdp.transitions.assign(2, Mat::Zero(3, 3));
  mdp.transitions[0] << 0, 0.5, 0.5, 0, 1, 0, 0, 0, 1;
  mdp.transitions[1] << 1, 0, 0, 0, 1, 0, 0, 0, 1;
  mdp.costs.resize(3, 2);
  mdp.costs << 1, 0.5, 0, 0, 1, 1;
  mdp.initial.resize(3);
  mdp.initial << 1, 0, 0;
  return mdp;
}

}  // namespace thor::tabular::testing

#endif  // THOR_TESTS_TABULAR_TEST_MDPS_H_
