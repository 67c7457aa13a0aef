# Walker walk: 200 labels (paper), a session every 20000 steps (B_Pref), 10 sessions.
pref:
  budget: 200
  feedback_every: 20000
