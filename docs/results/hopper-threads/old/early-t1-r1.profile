profile: iteration 0, 1 rank(s), 25098 steps: rollout 1.3533 s (env stepping 1.2948 s), advantages 0.0179 s, critic 0.2848 s, policy 0.2362 s, of which exchanges and reductions 0.0000 s
profile: iteration 1, 1 rank(s), 25097 steps: rollout 1.3419 s (env stepping 1.3029 s), advantages 0.0116 s, critic 0.2434 s, policy 0.1389 s, of which exchanges and reductions 0.0000 s
profile: iteration 2, 1 rank(s), 25187 steps: rollout 1.3590 s (env stepping 1.3319 s), advantages 0.0048 s, critic 0.2450 s, policy 0.1445 s, of which exchanges and reductions 0.0000 s
