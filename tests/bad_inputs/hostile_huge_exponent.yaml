# expect: FILE:4: fk.x: exponent 99999999 is too large (at most 16) in 'theta1**99999999'
name: arm
joints: [theta1]
fk: {x: theta1**99999999}
