# expect: FILE:4: fk.x: expected a number or an expression, found a boolean
name: arm
joints: [a]
fk: {x: yes}
