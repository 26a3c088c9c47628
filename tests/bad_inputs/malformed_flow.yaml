# expect: FILE:4: malformed YAML: expected ',' or ']', but got ':' (while parsing a flow sequence started on line 3)
name: arm
joints: [a, b
fk: {x: a}
