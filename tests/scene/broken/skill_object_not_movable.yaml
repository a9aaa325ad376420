# expect: not_movable 15:26
extends: base.yaml
name: skill_object_not_movable
scene:
  objects:
    mug:
      cylinder: {radius: 0.04, length: 0.1}
      pose: {xyz: [0.5, 0.3, 0.8]}
      movable: false
skills:
  library: rearranging
  skills:
    rearrange:
      type: rearrange
      params: {objects: [mug]}
      roles: [generator]
