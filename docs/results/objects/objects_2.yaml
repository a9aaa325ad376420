mosaic: 1
name: objects_2
description: 2 objects of mixed shapes into one area marked on a desk.
scene:
  robot:
    model: ur10e_gripper
    base: {xyz: [0.0, 0.0, 0.68], rpy_deg: [0, 0, 180]}
  fixtures:
    stand: {box: [0.2, 0.2, 0.68], pose: {xyz: [0.0, 0.0, 0.34]}}
    desk: {box: [0.7, 1.1, 0.04], pose: {xyz: [0.72, 0.0, 0.68]}, friction: 0.5}
  objects:
    dish: {cylinder: {radius: 0.11, length: 0.02}, mass: 0.3, pose: {xyz: [0.75, 0.1, 0.711]}}
    item0: {cylinder: {radius: 0.04, length: 0.12}, mass: 0.2, pose: {xyz: [0.55, 0.3, 0.761]}}
    item1: {box: [0.05, 0.05, 0.05], mass: 0.2, pose: {xyz: [0.5, -0.28, 0.726]}}
  regions:
    area: {center: [0.93, -0.2, 0.75], size: [0.26, 0.4, 0.1]}
goal:
  all:
    - object_in_region: {object: item0, region: area}
    - object_in_region: {object: item1, region: area}
skills: pkg:mosaic-spec/data/skills/tabletop.yaml
planner: {algorithm: mosaic, time_limit_s: 120, seed: 0}
