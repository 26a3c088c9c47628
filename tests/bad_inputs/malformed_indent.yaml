# expect: FILE:3: malformed YAML: mapping values are not allowed here
name: arm
  joints: [a]
fk: {x: a}
