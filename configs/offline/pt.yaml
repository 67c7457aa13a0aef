# PT (Preference Transformer, Kim et al. 2023; docs/algorithms/pt.md): PT's README run's network
# (embd 256, 1 layer, 4 heads, dropout 0.1, n_positions 1024, pref_attn_embd 256,
# use_weighted_sum False: the segment score is the mean of the per-step outputs), AdamW at 1e-4 on
# PT's warm-up-cosine schedule (10 % warm-up to 1e-3), minibatches of 256 pairs, trained once on
# labels=FILE with 10 % of the pairs held out (the early-stopping set and the reported accuracy);
# every transition relabelled by PT's windowed inference (seq_len 25, the last output), then mr's
# preparation and IQL (as configs/offline/mr.yaml). PT's README trains 10000 epochs; at 100-step
# segments one epoch over 450 pairs costs about a minute of one core here (bench/README.md), so
# the cap is 100 epochs with early stopping after 10 without a better held-out loss (a deviation:
# docs/algorithms/pt.md). keep: last: the last epoch's parameters, which is what PT's run keeps
# in effect (its best_model.pkl is the best evaluation loss on pairs it also trains on, so it
# comes late); keep: best_loss selects on the held-out loss instead (min_delta, patience). Flax's
# default initialisation, as PT's modules have it.
data:
  normalize_reward: true
  reward_scale: 1000
  reward_shift: 0.5
  action_clip: 1.0e-5
  normalize_states: false
reward:
  heldout: 0.1
  queries: 0
pt:
  embd: 256
  layers: 1
  heads: 4
  dropout: 0.1
  n_positions: 1024
  pref_attn_embd: 256
  weighted_sum: false
  lr: 1.0e-4
  peak_factor: 10
  warmup: 0.1
  weight_decay: 1.0e-4
  batch: 256
  epochs: 100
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
