# expect: unsupported_mesh 8:20
extends: base.yaml
name: unsupported_mesh
scene:
  fixtures:
    lamp:
      pose: {xyz: [1.0, 0.4, 0.8]}
      mesh: {file: not_a_mesh.stl}
