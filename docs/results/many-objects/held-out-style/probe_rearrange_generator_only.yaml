# Probe (issue 27, "the same rule for generators and connectors"): the two boxes of
# two_boxes_swap_corners with Rearrange a generator only. No connector can carry a box into
# its corner (Transport carries only what something holds, and no generator grasps a box),
# so it should be refused.
extends: two_boxes_swap_corners.yaml
name: probe_rearrange_generator_only
skills: generator_only_rearrange_library.yaml
