library: slide
description: >
  Slide a flat box across the table with the open jaws. The box is the object the goal
  puts in a region, the table the fixture it rests on, and targets are drawn from the
  goal's region, so the library names nothing of the scene.
skills:
  slide:
    type: slide
    roles: [connector]
