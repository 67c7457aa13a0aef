# Sokoban Push-5x5-2: 1000 preference labels (paper), a session every 2000 steps.
pref:
  budget: 1000
  feedback_every: 2000
