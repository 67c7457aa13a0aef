# hopper-medium-expert: D4RL's hopper-medium-expert-v2, or seer's own hopper-medium-expert-seer.hdf5 (seer dataset make).
# The task that evaluates the policy, and the paper's label budget for this kind of dataset
# (100 for medium-expert, 500 for medium-replay, as Preference Transformer's): the label file's
# last 100 pairs (PT's rule); a file with fewer is refused. The dataset and the label file are
# still given on the command line.
task: gym-hopper
reward:
  queries: 100
