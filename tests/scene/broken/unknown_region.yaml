# expect: unknown_region 5:45
extends: base.yaml
name: unknown_region
goal:
  object_in_region: {object: plate, region: bin_interior}
