# expect: FILE:4: parameters.L: expected a number, found a list
name: arm
joints: [a]
parameters: {L: [1, 2]}
fk: {x: L*a}
