# expect: FILE:4: fk.x: number 1e400 is not finite
name: arm
joints: [a]
fk: {x: 1e400*a}
