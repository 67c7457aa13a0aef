# IQL with the true reward (the paper's "IQL (reward)"; Kostrikov et al. 2022, MuJoCo settings;
# algorithms.md §b.6): expectile 0.7, β 3, weights clipped at 100, cosine actor schedule over the
# run, batch 256, 1M updates, evaluation every 5000 on 10 episodes. The dataset: rewards
# r · 1000 / (max − min trajectory return), actions clipped to ±(1 − 1e-5) (§c.9, §c.10).
data:
  normalize_reward: true
  reward_scale: 1000
  reward_shift: 0
  action_clip: 1.0e-5
  normalize_states: false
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
