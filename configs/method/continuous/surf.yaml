# SURF (Park et al. 2022) on PEBBLE for continuous control: pebble.yaml's settings (SAC, hard
# labels, 1000 seed + 9000 unsupervised steps, critic reset, an update per step) plus SURF's
# pseudo-labels (τ_u 0.99, λ_u 1, μ 4; README) and temporal cropping (windows of H + 2·5 steps,
# crop length H ± 5), with SURF's iteration count ceil(reward_update × labels / 128) and no early
# stop. inv_label_ratio 100 is SURF's walker setting (its only DMC run). reward_update stays
# PEBBLE's 50, not SURF's walker 1000 (docs/algorithms/surf.md item 7: 1000 costs hours per run on
# this CPU); restore it with pref.reward_epochs=1000.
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
surf:
  enabled: true
  threshold: 0.99
  lambda_u: 1.0
  mu: 4
  inv_label_ratio: 100
  window: 5
  crop: 5
  fixed_iterations: true
