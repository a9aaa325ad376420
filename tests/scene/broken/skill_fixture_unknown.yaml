# expect: unknown_fixture 8:25
extends: base.yaml
name: skill_fixture_unknown
skills:
  library: misspelt
  skills:
    pick:
      params: {fixture: tabel}
      type: edge_pick
      roles: [generator]
