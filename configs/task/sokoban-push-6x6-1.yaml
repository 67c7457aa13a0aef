# Sokoban Push-6x6-1: 300 preference labels (paper), a session every 2000 steps.
pref:
  budget: 300
  feedback_every: 2000
