# Probe (issue 27): the two boxes of two_boxes_swap_corners with Rearrange disabled in a
# library that extends the shipped one: only Transport is left, and nothing grasps a box.
# Should be refused at both goal parts.
extends: two_boxes_swap_corners.yaml
name: probe_rearrange_disabled
skills: no_rearrange_library.yaml
