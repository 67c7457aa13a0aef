# Cheetah run: 100 labels (paper), a session every 20000 steps (B_Pref), 10 sessions.
pref:
  budget: 100
  feedback_every: 20000
