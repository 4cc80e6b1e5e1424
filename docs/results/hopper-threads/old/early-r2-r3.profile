profile: iteration 0, 2 rank(s), 25098 steps: rollout 0.7203 s (env stepping 0.6434 s), advantages 0.0120 s, critic 0.1445 s, policy 0.1276 s, of which exchanges and reductions 0.0587 s
profile: iteration 1, 2 rank(s), 25097 steps: rollout 0.7157 s (env stepping 0.6527 s), advantages 0.0064 s, critic 0.1235 s, policy 0.0726 s, of which exchanges and reductions 0.0461 s
profile: iteration 2, 2 rank(s), 25187 steps: rollout 0.7322 s (env stepping 0.6730 s), advantages 0.0026 s, critic 0.1234 s, policy 0.0721 s, of which exchanges and reductions 0.0499 s
