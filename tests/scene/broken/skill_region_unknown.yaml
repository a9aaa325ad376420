# expect: unknown_region 8:24
extends: base.yaml
name: skill_region_unknown
skills:
  library: misspelt
  skills:
    move:
      params: {region: table_tpo}
      type: transport
      roles: [connector]
