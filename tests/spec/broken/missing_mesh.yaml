# expect: file_not_found 6:20
name: missing_mesh
scene:
  objects:
    mug:
      mesh: {file: meshes/mug.obj}
goal: {grasped: {object: mug}}
skills: lib.yaml
