# expect: FILE:2: name: expected a string, found a number
name: 5
joints: [a]
fk: {x: a}
