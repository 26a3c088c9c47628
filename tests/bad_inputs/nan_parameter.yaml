# expect: FILE:4: parameters.L: expected a finite number, found nan
name: arm
joints: [a]
parameters: {L: .nan}
fk: {x: L*cos(a)}
