# PEBBLE (Lee et al. 2021) on SAC-discrete: preferences with hard labels, critic reset after the
# first session, relabeling after every reward update.
agent:
  kind: sac_discrete
  # 0.5 log|A|, not Christodoulou's 0.98: near the maximum entropy the bonus α·H outweighs the
  # per-step cost, so lingering pays more than finishing (docs/algorithms/seer.md item 8).
  target_entropy_scale: 0.5
pref:
  enabled: true
  label_smoothing: 0.0
