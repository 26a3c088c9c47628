# expect: FILE:2: expected a mapping at the top level, found a list
- name: arm
- joints: [a]
