# expect: FILE:3: malformed YAML: found undefined alias 'j'
name: arm
joints: *j
fk: {x: a}
