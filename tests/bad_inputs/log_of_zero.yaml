# expect: FILE:5: fk.x: 'a + log(L)' has a constant part with no finite value: outside the domain of a function (sqrt or log of a negative number, asin/acos beyond 1?)
name: arm
joints: [a]
parameters: {L: 0}
fk: {x: a + log(L)}
