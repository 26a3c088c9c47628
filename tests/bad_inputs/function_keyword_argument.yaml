# expect: FILE:4: fk.x: keyword arguments are not allowed, in 'sin(x=a)'
name: arm
joints: [a]
fk: {x: sin(x=a)}
