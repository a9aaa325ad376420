# expect: invalid_value 8:30
library: truth_value
description: A library checked on its own; `true` is no overhang.
skills:
  pick:
    type: edge_pick
    roles: [generator]
    params: {min_overhang_m: true}
