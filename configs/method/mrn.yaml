# MRN, Meta-Reward-Net (Liu et al. 2022) on PEBBLE's discrete backbone, SAC-discrete (pebble.yaml):
# MRN changes reward learning only, so it sits on the backbone of the method it extends, as SURF's
# discrete preset does (docs/algorithms/mrn.md item 10). A bi-level reward step every 1000 env
# steps while the feedback budget lasts (MRN's walker num_meta_steps, its most frequent published
# setting; MRN has no discrete task), outer weight 0.1. PEBBLE's reward learning per session
# runs as well.
agent:
  kind: sac_discrete
  target_entropy_scale: 0.5
pref:
  enabled: true
  label_smoothing: 0.0
mrn:
  enabled: true
  meta_steps: 1000
  outer_weight: 0.1
