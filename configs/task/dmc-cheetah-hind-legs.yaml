# Cheetah on its hind legs (the paper's human experiment): 200 labels (paper), a session every
# 20000 steps (B_Pref), 10 sessions. Its reward is seer's own, for the scripted teacher and the
# evaluation only (src/seer/envs/mujoco/dmc.cc); with a person (pref.teacher=human) it is never
# used for the labels.
pref:
  budget: 200
  feedback_every: 20000
  human_instruction: "Which cheetah runs forward on its hind legs, front legs off the ground?"
