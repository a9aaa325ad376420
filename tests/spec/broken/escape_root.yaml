# expect: path_outside_root 8:9
name: escape_root
scene:
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
goal: {grasped: {object: plate}}
skills: ../../../somewhere.yaml
