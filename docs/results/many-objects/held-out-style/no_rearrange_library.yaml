# The shipped tabletop library with Rearrange disabled (for probe_rearrange_disabled.yaml).
library: tabletop_no_rearrange
extends: pkg:mosaic-spec/data/skills/tabletop.yaml
skills:
  rearrange: {enabled: false}
