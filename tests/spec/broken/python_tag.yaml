# expect: forbidden_tag 3:14
name: python_tag
description: !!python/object/apply:os.system ["echo pwned"]
scene: {}
goal: {grasped: {object: plate}}
skills: lib.yaml
