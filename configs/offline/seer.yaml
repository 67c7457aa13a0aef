# Offline SEER (paper Algorithm 2, continuous; docs/algorithms/offline.md "Offline SEER"): mr's
# reward ensemble (B-Pref's 3 members of 3 × 256 LeakyReLU with tanh outputs) trained once on
# labels=FILE with SEER's label smoothing λ = 0.05 (configs/method/seer.yaml), the dataset
# relabelled with r̂ and normalised as mr's (r̂ · 1000 / (max − min trajectory return) + 0.5),
# actions clipped to ±(1 − 1e-5); then per update the conservative estimate Q_ξ, V_ξ with T^β
# (β = 6, decisions.md item 6), in-sample, and the IQL backbone (expectile 0.7, AWR β 3, weights
# clipped at 100, cosine actor schedule) with η · L_reg in its actor loss, π̂ ∝ exp(Q_ξ / τ_reg):
# η = 0.3 and β = 6, chosen by results/offline/sweep/ (hopper-medium-replay-seer, seed 6, 40k
# updates; the paper gives neither for offline) and frozen since; τ_reg = 1 (printed), L_reg
# estimated in-sample as the forward KL on dataset actions (reg: awr; reverse_kl is the printed
# direction, on actions sampled from π).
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
  label_smoothing: 0.05
  heldout: 0.1
  queries: 0
iql:
  expectile: 0.7
  temperature: 3.0
  max_weight: 100
  cosine_schedule: true
offline_seer:
  eta: 0.3
  tau_reg: 1.0
  reg: awr
  reg_max_weight: 100
  beta: 6.0
  max_z: 7.0
  hidden: 256
  depth: 2
  q_lr: 3.0e-4
  v_lr: 3.0e-4
  tau: 0.005
train:
  steps: 1000000
  batch: 256
  eval_every: 5000
  eval_episodes: 10
