# expect: FILE:4: fk.x: function 'sin' must be called, as in sin(x), in 'sin'
name: arm
joints: [a]
fk: {x: sin}
