# LSTM (PT's non-Markovian baseline, its LSTMRewardModel and NMR trainer; docs/algorithms/pt.md):
# per step an MLP encoder of [s, a] (256, 128, 128), an LSTM of 128, a head on [encoder, LSTM]
# (128, 64, 64, then 1), ReLU and dropout 0.1 after every hidden layer; the segment score the sum
# of the per-step outputs; Adam at a constant 1e-3 (NMR: lstm_lr 1e-3, scheduler none; here AdamW
# with no decay and a flat schedule), minibatches of 256 pairs, 10 % of the pairs held out for
# early stopping and the reported accuracy; every transition relabelled by PT's windowed
# inference (seq_len 25, the last output), then mr's preparation and IQL (as
# configs/offline/mr.yaml). 300 epochs, the last one kept (keep: last, as for PT; best_loss
# would stop after 10 without a better held-out loss); Flax's default initialisation.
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
  embd: 256
  dropout: 0.1
  lr: 1.0e-3
  peak_factor: 1
  warmup: 0.1
  weight_decay: 0
  batch: 256
  epochs: 300
  patience: 10
  min_delta: 1.0e-3
  keep: last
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
