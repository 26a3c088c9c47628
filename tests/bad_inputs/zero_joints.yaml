# expect: FILE:3: joints: expected at least 1 entry, found 0
name: arm
joints: []
fk: {x: 1}
