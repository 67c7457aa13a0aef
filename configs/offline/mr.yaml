# MR (Markovian reward, Preference Transformer's baseline): the preference core's reward ensemble
# (B-Pref's 3 members of 3 × 256 LeakyReLU with tanh outputs, Adam 3e-4, minibatches of 128 pairs,
# at most 200 epochs, stop at 0.97 training accuracy, no label smoothing) trained once on
# labels=FILE with 10% of the pairs held out; every transition relabelled with the ensemble-mean
# r̂, then PT's normalisation for a learned reward on locomotion, r̂ · 1000 / (max − min
# trajectory return of r̂) + 0.5 (algorithms.md §c.9, environments.md §7.3), actions clipped to
# ±(1 − 1e-5), and IQL with its MuJoCo settings (as configs/offline/iql.yaml).
data:
  normalize_reward: true
  reward_scale: 1000
  reward_shift: 0.5
  action_clip: 1.0e-5
  normalize_states: false
reward:
  members: 3
  hidden: 256
  depth: 3
  lr: 3.0e-4
  batch: 128
  epochs: 200
  stop_accuracy: 0.97
  label_smoothing: 0
  heldout: 0.1
  queries: 0
iql:
  expectile: 0.7
  temperature: 3.0
  max_weight: 100
  cosine_schedule: true
train:
  steps: 1000000
  batch: 256
  eval_every: 5000
  eval_episodes: 10
