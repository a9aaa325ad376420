# Probe (issue 27): on the Panda, whose jaws open 8 cm (two 4 cm strokes), a 9 cm-wide can
# to a spot. No skill can grasp it, so it should be refused; the Panda's Rearrange says
# "the open jaws take 10 cm" (the UR10e gripper's span, the skill's default max_width_m).
extends: panda_two_cans_swap.yaml
name: probe_panda_fat_can
scene:
  objects:
    can_red: {cylinder: {radius: 0.045, length: 0.09}, mass: 0.25, pose: {xyz: [0.32, 0.12, 0.7951]}}
