# expect: home_out_of_limits 6:24
extends: base.yaml
name: home_out_of_limits
scene:
  robot:
    home_deg: [0, -90, 200, -90, -90, 0]
