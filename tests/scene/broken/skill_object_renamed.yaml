# expect: unknown_object 17:24
name: skill_object_renamed
scene:
  fixtures:
    table: {box: [0.8, 1.0, 0.05], pose: {xyz: [0.75, 0.0, 0.725]}}
  objects:
    dish:
      cylinder: {radius: 0.12, length: 0.02}
      pose: {xyz: [0.75, 0.05, 0.76]}
goal: {grasped: {object: dish}}
skills:
  library: written_for_a_plate
  skills:
    pick:
      type: edge_pick
      roles: [generator]
      params: {object: plate}
