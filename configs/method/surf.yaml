# SURF (Park et al. 2022) on PEBBLE's discrete backbone, SAC-discrete (pebble.yaml): SURF is a
# change to reward learning only, so it sits on the backbone of the method it extends, as the
# paper's baselines do (docs/algorithms/surf.md item 9). Pseudo-labels τ_u 0.99, λ_u 1, μ 4,
# inv_label_ratio 10 (SURF's default and Meta-World setting), windows of H + 2·5 steps, crop
# H ± 5, SURF's iteration count with the task's reward_update.
agent:
  kind: sac_discrete
  target_entropy_scale: 0.5
pref:
  enabled: true
  label_smoothing: 0.0
surf:
  enabled: true
  threshold: 0.99
  lambda_u: 1.0
  mu: 4
  inv_label_ratio: 10
  window: 5
  crop: 5
  fixed_iterations: true
