# expect: FILE:2: missing required key 'joints'
name: arm
fk: {x: cos(a)}
