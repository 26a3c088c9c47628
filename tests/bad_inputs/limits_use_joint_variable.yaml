# expect: FILE:3: joints[0].limits[0]: unknown name 'a' in '-a'; expected a number, a parameter or pi (joint variables are not allowed here)
name: arm
joints: [{name: a, limits: [-a, 1]}]
fk: {x: a}
