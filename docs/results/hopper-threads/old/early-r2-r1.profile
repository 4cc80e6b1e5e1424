profile: iteration 0, 2 rank(s), 25098 steps: rollout 0.7356 s (env stepping 0.6461 s), advantages 0.0121 s, critic 0.1449 s, policy 0.1230 s, of which exchanges and reductions 0.0624 s
profile: iteration 1, 2 rank(s), 25097 steps: rollout 0.7270 s (env stepping 0.6545 s), advantages 0.0069 s, critic 0.1314 s, policy 0.0728 s, of which exchanges and reductions 0.0554 s
profile: iteration 2, 2 rank(s), 25187 steps: rollout 0.7262 s (env stepping 0.6690 s), advantages 0.0027 s, critic 0.1244 s, policy 0.0724 s, of which exchanges and reductions 0.0501 s
