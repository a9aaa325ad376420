# A cube from the Drake wheel standing on the table top (the frame the SDF names
# top_center), turned 30 degrees about z.
directives:
  - add_model:
      name: cube
      file: package://drake/examples/kuka_iiwa_arm/models/objects/simple_cuboid.urdf
      default_free_body_pose:
        base_link:
          base_frame: table::top_center
          translation: [0.0, 0.2, 0.03]
          rotation: !Rpy { deg: [0.0, 0.0, 30.0] }
