# Uniformly random actions: a baseline, and the default run until the learning methods land.
agent:
  kind: random
