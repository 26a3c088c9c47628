# expect: FILE:3: joints[0].limits: a continuous joint has no limits; use type: revolute to give limits
name: arm
joints: [{name: a, type: continuous, limits: [-1, 1]}]
fk: {x: cos(a)}
