# expect: unknown_object 8:24
extends: base.yaml
name: skill_object_misspelt
skills:
  library: misspelt
  skills:
    pick:
      params: {object: plat}
      type: edge_pick
      roles: [generator]
