# expect: file_not_found 5:15
extends: base.yaml
name: directives_file_missing
scene:
  directives: scene.dmd.yml
