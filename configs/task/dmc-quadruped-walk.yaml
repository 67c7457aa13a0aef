# Quadruped walk: 1000 labels (paper), a session every 30000 steps (B_Pref), 10 sessions.
pref:
  budget: 1000
  feedback_every: 30000
