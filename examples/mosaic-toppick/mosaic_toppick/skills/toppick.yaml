library: toppick
description: >
  Pick small boxes and upright cans from above, and carry them: top_pick is the
  generator (each pick starts where it proposes, or from a state the planner reached),
  the built-in transport the connector that carries what it holds to where the goal
  wants it. Neither names anything of the scene: top_pick acts on every object the goal
  puts in a region that it fits, one instance per object.
skills:
  top_pick:
    type: top_pick
    roles: [generator]
    params:
      grasps: grasps.json          # the checkpoint, next to this file
  transport:
    type: transport
    roles: [connector]
