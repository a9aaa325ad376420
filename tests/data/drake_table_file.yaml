# yaml-language-server: $schema=../../mosaic_spec/data/schemas/task.schema.json
# drake_table.yaml with its directives in a .dmd.yaml file of their own.
extends: drake_table.yaml
name: drake_table_file
scene:
  directives: drake_table.dmd.yaml
