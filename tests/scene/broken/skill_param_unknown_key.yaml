# expect: unknown_key 8:16
extends: base.yaml
name: skill_param_unknown_key
skills:
  library: misspelt
  skills:
    pick:
      params: {overhang: [0.05, 0.08]}
      type: edge_pick
      roles: [generator]
