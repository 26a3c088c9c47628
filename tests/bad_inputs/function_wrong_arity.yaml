# expect: FILE:4: fk.x: atan2 takes 2 argument(s) in 'atan2(a)'
name: arm
joints: [a]
fk: {x: atan2(a)}
