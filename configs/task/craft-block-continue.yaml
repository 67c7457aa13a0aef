# CraftEnv block-shaped building, joint control, CraftEnv's plan continuation.
# 1000 preference labels (paper), a session every 2000 steps (the paper's discrete schedule).
# An episode is 50 steps (max_steps 48), so a segment is one whole episode
# (docs/envs/craftenv.md).
pref:
  budget: 1000
  feedback_every: 2000
  segment: 50
