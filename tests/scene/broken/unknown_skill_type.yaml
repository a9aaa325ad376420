# expect: unknown_skill_type 7:18
extends: base.yaml
name: unknown_skill_type
skills:
  library: typo
  skills:
    pick: {type: edge_pik, roles: [generator]}
