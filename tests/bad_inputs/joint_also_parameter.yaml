# expect: FILE:3: joints[0].name: 'L' is also a parameter name
name: arm
joints: [L]
parameters: {L: 1}
fk: {x: L}
