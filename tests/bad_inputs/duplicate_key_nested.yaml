# expect: FILE:7: fk.x: duplicate key 'x' (first given on line 5)
name: arm
joints: [a]
fk:
  x: cos(a)
  y: sin(a)
  x: a
