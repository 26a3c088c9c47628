# expect: FILE:4: parameters: expected a mapping of name: number, found a list
name: arm
joints: [a]
parameters: [1, 2]
fk: {x: a}
