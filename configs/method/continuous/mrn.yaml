# MRN, Meta-Reward-Net (Liu et al. 2022) on PEBBLE for continuous control: pebble.yaml's settings
# plus a bi-level reward step every 1000 env steps while the feedback budget lasts (MRN's walker
# num_meta_steps; its only DMC setting, used here for every DMC task), outer weight 0.1
# (docs/algorithms/mrn.md). PEBBLE's reward learning per session runs as well.
agent:
  kind: sac
  update_every: 1
  batch: 256
train:
  seed_steps: 1000
  unsup_steps: 9000
pref:
  enabled: true
  label_smoothing: 0.0
  reward_epochs: 50
mrn:
  enabled: true
  meta_steps: 1000
  outer_weight: 0.1
