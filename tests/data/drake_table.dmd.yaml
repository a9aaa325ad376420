# The table and cube of drake_table.yaml as a Drake user keeps them: a directives file
# of its own, with a frame for the table top and the cube's pose relative to it. The
# cube comes from a nested file, relative to this one.
directives:
  - add_model:
      name: table
      file: package://drake/examples/kuka_iiwa_arm/models/table/extra_heavy_duty_table_surface_only_collision.sdf
  - add_frame:
      name: table_origin
      X_PF:
        base_frame: world
        translation: [0.75, 0.0, -0.0145]
        rotation: !Rpy { deg: [0.0, 0.0, 0.0] }
  - add_weld:
      parent: table_origin
      child: table::link
  - add_directives:
      file: drake_cube.dmd.yaml
