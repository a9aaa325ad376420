# Probe (issue 27): a goal `any:` whose two branches are both unserved (the ball, the
# movable: false can): should be refused.
extends: refuse_ball_and_fixed_can.yaml
name: probe_any_both_unserved
goal:
  all:
    - any:
        - object_in_region: {object: ball, region: spot_ball}
        - object_in_region: {object: fixed_can, region: spot_can}
