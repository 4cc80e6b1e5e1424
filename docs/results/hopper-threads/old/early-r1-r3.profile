profile: iteration 0, 1 rank(s), 25098 steps: rollout 1.3579 s (env stepping 1.2951 s), advantages 0.0180 s, critic 0.2802 s, policy 0.2295 s, of which exchanges and reductions 0.0000 s
profile: iteration 1, 1 rank(s), 25097 steps: rollout 1.3492 s (env stepping 1.3091 s), advantages 0.0116 s, critic 0.2436 s, policy 0.1466 s, of which exchanges and reductions 0.0000 s
profile: iteration 2, 1 rank(s), 25187 steps: rollout 1.3646 s (env stepping 1.3375 s), advantages 0.0048 s, critic 0.2448 s, policy 0.1390 s, of which exchanges and reductions 0.0000 s
