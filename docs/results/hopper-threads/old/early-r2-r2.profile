profile: iteration 0, 2 rank(s), 25098 steps: rollout 0.7323 s (env stepping 0.6477 s), advantages 0.0125 s, critic 0.1447 s, policy 0.1197 s, of which exchanges and reductions 0.0606 s
profile: iteration 1, 2 rank(s), 25097 steps: rollout 0.7230 s (env stepping 0.6534 s), advantages 0.0069 s, critic 0.1234 s, policy 0.0723 s, of which exchanges and reductions 0.0529 s
profile: iteration 2, 2 rank(s), 25187 steps: rollout 0.7274 s (env stepping 0.6709 s), advantages 0.0026 s, critic 0.1232 s, policy 0.0717 s, of which exchanges and reductions 0.0485 s
