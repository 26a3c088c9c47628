# expect: FILE:4: fk.x: exp/log calls nested 4 deep in 'exp(exp(exp(exp(a))))'; at most 3 are allowed (exp(exp(exp(exp(x)))) overflows for x > 0.7)
name: arm
joints: [a]
fk: {x: "exp(exp(exp(exp(a))))"}
