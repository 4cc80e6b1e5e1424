profile: iteration 0, 1 rank(s), 25098 steps: rollout 1.3542 s (env stepping 1.2920 s), advantages 0.0179 s, critic 0.2848 s, policy 0.2279 s, of which exchanges and reductions 0.0000 s
profile: iteration 1, 1 rank(s), 25097 steps: rollout 1.3583 s (env stepping 1.3188 s), advantages 0.0117 s, critic 0.2432 s, policy 0.1413 s, of which exchanges and reductions 0.0000 s
profile: iteration 2, 1 rank(s), 25187 steps: rollout 1.3697 s (env stepping 1.3425 s), advantages 0.0048 s, critic 0.2454 s, policy 0.1422 s, of which exchanges and reductions 0.0000 s
