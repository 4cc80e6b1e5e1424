profile: iteration 0, 1 rank(s), 25098 steps: rollout 1.3544 s (env stepping 1.2976 s), advantages 0.0160 s, critic 0.2779 s, policy 0.2260 s, of which exchanges and reductions 0.0000 s
profile: iteration 1, 1 rank(s), 25097 steps: rollout 1.3400 s (env stepping 1.3031 s), advantages 0.0108 s, critic 0.2410 s, policy 0.1384 s, of which exchanges and reductions 0.0000 s
profile: iteration 2, 1 rank(s), 25187 steps: rollout 1.3627 s (env stepping 1.3360 s), advantages 0.0049 s, critic 0.2426 s, policy 0.1429 s, of which exchanges and reductions 0.0000 s
