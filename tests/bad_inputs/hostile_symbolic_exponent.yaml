# expect: FILE:4: fk.x: exponents must be numbers, in 'theta1**theta1'
name: arm
joints: [theta1]
fk: {x: theta1**theta1}
