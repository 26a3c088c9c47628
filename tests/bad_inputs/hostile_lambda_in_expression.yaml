# expect: FILE:4: fk.x: a lambda is not allowed in 'a + (lambda: 0)'; use numbers, names, + - * / ** and the functions sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: "a + (lambda: 0)"}
