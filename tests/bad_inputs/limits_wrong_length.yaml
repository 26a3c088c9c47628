# expect: FILE:3: joints[0].limits: expected a list of 2 entries, found 3
name: arm
joints: [{name: a, limits: [-1, 0, 1]}]
fk: {x: a}
