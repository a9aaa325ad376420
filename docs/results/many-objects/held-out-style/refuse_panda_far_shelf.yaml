# Should be REFUSED (issue 27), on the Panda (reach about 0.86 m): two cans, one to a spot on
# its table (servable), one onto a shelf 1.5 m away.
extends: panda_two_cans_swap.yaml
name: refuse_panda_far_shelf
scene:
  fixtures:
    shelf: {box: [0.3, 0.6, 0.05], pose: {xyz: [1.5, 0.0, 0.725]}}
  regions:
    shelf_top: {on: shelf}
goal:
  all:
    - object_in_region: {object: can_red, region: spot_a}
    - object_in_region: {object: can_blue, region: shelf_top}
