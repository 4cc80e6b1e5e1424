// Oracles shared by the tests of the network oracle and its file.
#ifndef THOR_TESTS_ALGOS_TEST_ORACLES_H_
#define THOR_TESTS_ALGOS_TEST_ORACLES_H_

#include "thor/algos/mlp_oracle.h"
#include "thor/core/rng.h"
#include "thor/nn/mlp.h"

namespace thor::algos {

// A small oracle on 2-d observations, horizon 20, with hand-picked standardisation and target scale.
inline MlpOracle SomeOracle() {
  nn::Mlp net(/*in_dim=*/3, {5}, /*out_dim=*/1);
  Rng rng(11);
  net.InitGlorot(rng, 1.0);
  return MlpOracle(net, (Vec(3) << 0.5, -1, 10).finished(), (Vec(3) << 2, 0.25, 5).finished(),
                   /*target_mean=*/-40, /*target_scale=*/7, /*horizon=*/20);
}

}  // namespace thor::algos

#endif  // THOR_TESTS_ALGOS_TEST_ORACLES_H_
