# PEBBLE (Lee et al. 2021) on SAC-discrete: preferences with hard labels, critic reset after the
# first session, relabeling after every reward update.
agent:
  kind: sac_discrete
pref:
  enabled: true
  label_smoothing: 0.0
