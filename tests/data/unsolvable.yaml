# yaml-language-server: $schema=../../mosaic_spec/data/schemas/task.schema.json
# A task no plan can solve (the library can pick the plate but never let go of it), for
# tests of interrupted and timed-out solves: the planner keeps working until stopped.
extends: plate_at_edge.yaml
name: unsolvable
skills:
  library: pick_only
  skills:
    pick:
      type: edge_pick
      roles: [generator]
      params: {object: plate, fixture: table, edges: ["-y"]}
    transport:           # inherited from the base (mappings merge), switched off here
      type: transport
      roles: [connector]
      enabled: false
