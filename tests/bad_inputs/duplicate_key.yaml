# expect: FILE:5: name: duplicate key 'name' (first given on line 2)
name: arm
joints: [a]
fk: {x: cos(a)}
name: arm2
