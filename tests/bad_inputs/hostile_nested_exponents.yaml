# expect: FILE:4: fk.x: nested exponents multiply to 64 (at most 16) in '((theta1**4)**4)**4'
name: arm
joints: [theta1]
fk: {x: ((theta1**4)**4)**4}
