profile: iteration 0, 1 rank(s), 25098 steps: rollout 0.8050 s (env stepping 0.7386 s), advantages 0.0175 s, critic 0.2836 s, policy 0.2361 s, of which exchanges and reductions 0.0000 s
profile: iteration 1, 1 rank(s), 25097 steps: rollout 0.7854 s (env stepping 0.7435 s), advantages 0.0114 s, critic 0.2393 s, policy 0.1405 s, of which exchanges and reductions 0.0000 s
profile: iteration 2, 1 rank(s), 25187 steps: rollout 0.7817 s (env stepping 0.7518 s), advantages 0.0049 s, critic 0.2443 s, policy 0.1420 s, of which exchanges and reductions 0.0000 s
