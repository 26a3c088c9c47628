# expect: FILE:5: fk.x: unknown name 'L2' in 'L2*cos(a)'; expected a joint variable, a parameter or pi
name: arm
joints: [a]
parameters: {L1: 1}
fk: {x: L2*cos(a)}
