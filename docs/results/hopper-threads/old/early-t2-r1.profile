profile: iteration 0, 1 rank(s), 25098 steps: rollout 0.8157 s (env stepping 0.7503 s), advantages 0.0182 s, critic 0.2810 s, policy 0.2357 s, of which exchanges and reductions 0.0000 s
profile: iteration 1, 1 rank(s), 25097 steps: rollout 0.7820 s (env stepping 0.7398 s), advantages 0.0113 s, critic 0.2417 s, policy 0.1384 s, of which exchanges and reductions 0.0000 s
profile: iteration 2, 1 rank(s), 25187 steps: rollout 0.7868 s (env stepping 0.7566 s), advantages 0.0048 s, critic 0.2434 s, policy 0.1407 s, of which exchanges and reductions 0.0000 s
