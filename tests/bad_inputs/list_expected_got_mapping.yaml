# expect: FILE:3: joints: expected a list, found a mapping
name: arm
joints: {a: 1}
fk: {x: a}
