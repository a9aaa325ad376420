# Probe (issue 27): a goal `any:` of two branches, the ball (no skill grasps it) to its spot
# or the box to its spot. The box's branch is servable, so the task should validate.
# (Written under `all:`: `extends` deep-merges the goal mapping, so a bare `any:` here would
# sit beside the base's `all:`, which validate refuses as a condition of two keys.)
extends: refuse_ball_and_fixed_can.yaml
name: probe_any_branch
goal:
  all:
    - any:
        - object_in_region: {object: ball, region: spot_ball}
        - object_in_region: {object: box, region: spot_box}
