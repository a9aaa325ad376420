# expect: not_a_mapping 2:1
- name: a_list
- scene: {}
