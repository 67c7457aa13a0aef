# Sokoban Push-7x7-2: 1000 preference labels (paper), a session every 2000 steps.
pref:
  budget: 1000
  feedback_every: 2000
