# The same three cans, with the plate named as staying on the table: push and pick act on
# the plate, whose part of the goal holds from the start (once 60 of 96 calls went to it).
extends: three_cans_tray.yaml
name: three_cans_plate_stays
goal:
  all:
    - object_in_region: {object: can_a, region: tray}
    - object_in_region: {object: can_b, region: tray}
    - object_in_region: {object: can_c, region: tray}
    - object_in_region: {object: plate, region: table_top}
