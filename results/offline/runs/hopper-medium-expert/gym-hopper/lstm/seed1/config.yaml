# written by seer 0.1.0, commit 870c35434e43c1955be07ba4cfc1de13cb0aec8a
task: "gym-hopper"
dataset: "/work/main/results/offline/data/hopper-medium-expert-seer.hdf5"
method: "lstm"
preset: "hopper-medium-expert"
labels: "/work/main/results/offline/labels/hopper-medium-expert-seer.s1.labels"
seed: 1
threads: 1
name: "seed1"
runs_dir: "results/offline/runs/hopper-medium-expert"
train:
  steps: 40000
  batch: 256
  eval_every: 4000
  eval_episodes: 10
  checkpoint_keep: 2
  progress_seconds: 600.0
  value_tail: 500
score:
  expert_return: 3389.630367868877
data:
  normalize_reward: true
  reward_scale: 1000.0
  reward_shift: 0.5
  action_clip: 1e-05
  normalize_states: false
iql:
  hidden: 256
  depth: 2
  actor_lr: 3e-04
  critic_lr: 3e-04
  value_lr: 3e-04
  gamma: 0.99
  tau: 0.005
  expectile: 0.7
  temperature: 3.0
  max_weight: 100.0
  log_std_min: -5.0
  log_std_max: 2.0
  cosine_schedule: true
  schedule_steps: 40000
td3bc:
  hidden: 256
  depth: 2
  actor_lr: 3e-04
  critic_lr: 3e-04
  gamma: 0.99
  tau: 0.005
  policy_noise: 0.2
  noise_clip: 0.5
  policy_delay: 2
  alpha: 2.5
reward:
  members: 3
  hidden: 256
  depth: 3
  lr: 3e-04
  batch: 128
  epochs: 200
  stop_accuracy: 0.97
  label_smoothing: 0.0
  heldout: 0.1
  queries: 100
pt:
  embd: 256
  layers: 1
  heads: 4
  dropout: 0.1
  n_positions: 1024
  pref_attn_embd: 256
  weighted_sum: false
  lr: 1e-04
  peak_factor: 10.0
  warmup: 0.1
  weight_decay: 1e-04
  batch: 256
  epochs: 100
  patience: 10
  keep: "best_loss"
  min_delta: 0.001
  seq_len: 25
lstm:
  embd: 256
  dropout: 0.1
  lr: 0.001
  peak_factor: 1.0
  warmup: 0.1
  weight_decay: 0.0
  batch: 16
  epochs: 50
  patience: 50
  keep: "last"
  min_delta: 0.001
  seq_len: 25
offline_seer:
  eta: 0.1
  tau_reg: 1.0
  reg: "awr"
  reg_max_weight: 100.0
  beta: 6.0
  max_z: 7.0
  hidden: 256
  depth: 2
  q_lr: 3e-04
  v_lr: 3e-04
  tau: 0.005
ipl:
  chi2_coeff: 0.5
  replay_weight: 0.5
  target_clipping: true
  feedback_pairs: 8
  feedback_steps: 64
