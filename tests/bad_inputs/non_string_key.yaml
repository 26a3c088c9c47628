# expect: FILE:5: fk: keys must be plain strings
name: arm
joints: [a]
fk:
  ? [x, y]
  : a
