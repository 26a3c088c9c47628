# expect: FILE:4: malformed YAML: control character U+0007 is not allowed in YAML text
name: arm
joints: [a]
fk: {x: a}
