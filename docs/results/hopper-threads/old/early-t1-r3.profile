profile: iteration 0, 1 rank(s), 25098 steps: rollout 1.3558 s (env stepping 1.2955 s), advantages 0.0174 s, critic 0.2837 s, policy 0.2334 s, of which exchanges and reductions 0.0000 s
profile: iteration 1, 1 rank(s), 25097 steps: rollout 1.3440 s (env stepping 1.3055 s), advantages 0.0120 s, critic 0.2446 s, policy 0.1414 s, of which exchanges and reductions 0.0000 s
profile: iteration 2, 1 rank(s), 25187 steps: rollout 1.3590 s (env stepping 1.3320 s), advantages 0.0048 s, critic 0.2467 s, policy 0.1445 s, of which exchanges and reductions 0.0000 s
