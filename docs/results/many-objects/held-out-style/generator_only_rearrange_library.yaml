# The shipped tabletop library with Rearrange as a generator only (for
# probe_rearrange_generator_only.yaml): it clears worlds but never connects into a region.
library: tabletop_rearrange_generator_only
extends: pkg:mosaic-spec/data/skills/tabletop.yaml
skills:
  rearrange: {roles: [generator]}
