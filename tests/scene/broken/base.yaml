# The valid scene the broken tasks here change one thing of (not itself broken, and
# not a task on its own: it is only ever extended).
mosaic: 1
name: scene_base
scene:
  robot:
    base: {xyz: [0.0, 0.0, 0.75], rpy_deg: [0, 0, 180]}
  fixtures:
    pedestal:
      box: [0.2, 0.2, 0.75]
      pose: {xyz: [0.0, 0.0, 0.375]}
    table:
      box: [0.8, 1.0, 0.05]
      pose: {xyz: [0.75, 0.0, 0.725]}
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      pose: {xyz: [0.75, 0.05, 0.76]}
  regions:
    table_top: {on: table}
goal:
  object_in_region: {object: plate, region: table_top}
skills:
  library: scene_checks
  skills:
    pick: {type: edge_pick, roles: [generator]}
