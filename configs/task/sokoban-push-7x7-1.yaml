# Sokoban Push-7x7-1: 300 preference labels (paper), a session every 2000 steps.
pref:
  budget: 300
  feedback_every: 2000
