# Sokoban Push-6x6-2: 1000 preference labels (paper), a session every 2000 steps.
pref:
  budget: 1000
  feedback_every: 2000
