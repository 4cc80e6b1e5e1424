profile: iteration 0, 1 rank(s), 25098 steps: rollout 1.3656 s (env stepping 1.3037 s), advantages 0.0178 s, critic 0.2877 s, policy 0.2327 s, of which exchanges and reductions 0.0000 s
profile: iteration 1, 1 rank(s), 25097 steps: rollout 1.3464 s (env stepping 1.3068 s), advantages 0.0120 s, critic 0.2482 s, policy 0.1405 s, of which exchanges and reductions 0.0000 s
profile: iteration 2, 1 rank(s), 25187 steps: rollout 1.3842 s (env stepping 1.3564 s), advantages 0.0049 s, critic 0.2489 s, policy 0.1420 s, of which exchanges and reductions 0.0000 s
