# A minimal skill library that the broken tasks load against; it is not itself broken.
library: test
skills:
  pick: {type: edge_pick, roles: [generator]}
