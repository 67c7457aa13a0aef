# written by seer 0.1.0, commit 8a533560eade9a0f0e469e6cad98ec60a6fb69ce
task: "dmc-cheetah-hind-legs"
method: "sac"
seed: 5
threads: 1
name: "seed5"
runs_dir: "results/human/runs"
train:
  steps: 100000
  seed_steps: 1000
  unsup_steps: 0
  eval_every: 10000
  eval_episodes: 10
  checkpoint_keep: 2
  progress_seconds: 600.0
  late_rewards: true
  replay_capacity: 1000000
  value_states: 10000
  value_tail: 500
  actor_every: 100000
agent:
  kind: "sac"
  lr: 1e-04
  gamma: 0.99
  batch: 256
  update_every: 1
  target_update_every: 8000
  eps_start: 1.0
  eps_end: 0.01
  eps_fraction: 0.5
  td_loss: "squared"
  init_temperature: 0.2
  target_entropy_scale: 0.98
  preset: "cpu"
  hidden: 0
  sac_lr: 0.0
pref:
  enabled: false
  budget: 200
  sessions: 10
  feedback_every: 8000
  segment: 50
  sampling: "disagreement"
  first_uniform: true
  label_smoothing: 0.0
  reward_epochs: 200
  members: 3
  reward_lr: 3e-04
  teacher: "oracle"
  human_timeout: 900.0
  human_gold_rate: 0.1
  human_keep_stepping: false
  human_frame_size: 0
  human_instruction: "Which cheetah runs forward on its hind legs, front legs off the ground?"
  ties: "equal"
  reset_critic: true
  reset_updates: 100
  heldout_pairs: 200
  shuffle_labels: false
seer:
  graph: false
  eta: 6.0
  temperature: 1.0
  reverse_kl: false
  update_batch: 32
  q_xi: false
  beta: 6.0
  tau_reg: 1.0
  tau_reg_alpha: false
surf:
  enabled: false
  threshold: 0.99
  lambda_u: 1.0
  mu: 4
  inv_label_ratio: 10
  window: 5
  crop: 5
  fixed_iterations: true
  unlabeled_capacity: 500000
mrn:
  enabled: false
  meta_steps: 5000
  outer_weight: 0.1
