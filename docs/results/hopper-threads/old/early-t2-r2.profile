profile: iteration 0, 1 rank(s), 25098 steps: rollout 0.8034 s (env stepping 0.7394 s), advantages 0.0172 s, critic 0.2830 s, policy 0.2301 s, of which exchanges and reductions 0.0000 s
profile: iteration 1, 1 rank(s), 25097 steps: rollout 0.7860 s (env stepping 0.7444 s), advantages 0.0120 s, critic 0.2416 s, policy 0.1394 s, of which exchanges and reductions 0.0000 s
profile: iteration 2, 1 rank(s), 25187 steps: rollout 0.7902 s (env stepping 0.7607 s), advantages 0.0050 s, critic 0.2420 s, policy 0.1405 s, of which exchanges and reductions 0.0000 s
