# pre-commit hooks of mosaic-spec, in the manner of check-jsonschema's: one id per check,
# `language: python` (pre-commit installs this package), file patterns that users override.
#
#   - repo: URL-OF-MOSAIC-SPEC     # the git repository this file is in
#     rev: v0.1.0
#     hooks:
#       - id: mosaic-validate
- id: mosaic-validate
  name: Validate mosaic-spec tasks and skill libraries
  description: >
    The schema, skill and planner names, skill params and checkpoints of every task and
    skill library (mosaic validate --no-scene: no Drake, a second or so per file).
  entry: mosaic validate --no-scene
  language: python
  # The registered robot `panda` (tasks/panda_plate_transport.yaml) is example-robot-data's;
  # a library without Panda tasks can set `additional_dependencies: []` to skip it.
  additional_dependencies: ["example-robot-data==6.0.0"]
  files: '(^|/)(tasks|skills)/.*\.(ya?ml|yaml\.j2)$'
  require_serial: true
- id: mosaic-validate-scene
  name: Validate mosaic-spec tasks and their compiled scenes
  description: >
    mosaic validate in full: also compiles each task's Drake scene and checks the start
    (penetration, joint limits, objects at rest); a few seconds per task.
  entry: mosaic validate
  language: python
  additional_dependencies: ["example-robot-data==6.0.0"]
  files: '(^|/)(tasks|skills)/.*\.(ya?ml|yaml\.j2)$'
  require_serial: true
