# CraftEnv block-shaped building with CraftEnv's shipped max_steps 18 (20-step episodes), joint control.
# 1000 preference labels (paper), a session every 2000 steps (the paper's discrete schedule).
# A segment is one whole 20-step episode (docs/envs/craftenv.md): a shorter one would cut the
# final diff apart from the moves that made it, a longer one would be padded.
pref:
  budget: 1000
  feedback_every: 2000
  segment: 20
