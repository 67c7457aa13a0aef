# LSTM (PT's non-Markovian baseline; docs/algorithms/pt.md): an LSTM of 256 over [s, a] with a
# per-step MLP head (256, ReLU, 1), the segment score the sum of the per-step outputs, trained as
# pt (AdamW 1e-4 on PT's warm-up-cosine schedule, minibatches of 256 pairs, 10 % of the pairs
# held out for early stopping and the reported accuracy), every transition relabelled by PT's
# windowed inference (seq_len 25, the last output), then mr's preparation and IQL (as
# configs/offline/mr.yaml). One epoch over 450 pairs of 100 steps costs about 6 s of one core
# (bench/README.md): at most 300 epochs, early stopping after 10 without a better accuracy.
data:
  normalize_reward: true
  reward_scale: 1000
  reward_shift: 0.5
  action_clip: 1.0e-5
  normalize_states: false
reward:
  heldout: 0.1
  queries: 0
lstm:
  hidden: 256
  head_hidden: 256
  lr: 1.0e-4
  peak_factor: 10
  warmup: 0.1
  weight_decay: 1.0e-4
  batch: 256
  epochs: 300
  patience: 10
  seq_len: 25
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
