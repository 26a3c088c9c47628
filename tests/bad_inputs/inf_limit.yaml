# expect: FILE:3: joints[0].limits[0]: expected a finite number, found -inf
name: arm
joints: [{name: a, limits: [-.inf, 1]}]
fk: {x: a}
