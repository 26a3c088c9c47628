# expect: FILE:3: joints[0]: a YAML alias (*name) refers to a collection that contains it
name: arm
joints: &j [*j]
fk: {x: a}
