# expect: FILE:4: fk.x: a product of 13 factors in 'a*a*a*a*a*a*a*a*a*a*a*a*a'; at most 12 are allowed (name a part as a parameter, or write fewer factors)
name: arm
joints: [a]
fk: {x: "a*a*a*a*a*a*a*a*a*a*a*a*a"}
