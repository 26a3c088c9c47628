# expect: FILE:3: joints[2].name: duplicate joint name 'a' (also joints[0])
name: arm
joints: [a, b, a]
fk: {x: a + b}
