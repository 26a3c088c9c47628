# expect: FILE:5: joints[0]: YAML merge keys (<<) are not supported; write the keys out
defaults: &d {limits: [-1, 1]}
name: arm
joints:
  - {<<: *d, name: a}
fk: {x: a}
