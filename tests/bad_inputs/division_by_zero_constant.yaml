# expect: FILE:4: fk.x: 'a/(1 - 1)' has a constant part with no finite value: division by zero
name: arm
joints: [a]
fk: {x: a/(1 - 1)}
