# expect: FILE:4: fk.x: cannot parse expression 'cos(a)) + 1': unmatched ')'
name: arm
joints: [a]
fk: {x: cos(a)) + 1}
