# expect: FILE:4: fk.x: call of 'sum' is not allowed in "sum(open('MARKER', 'w') for _ in 'x')"; allowed functions: sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: "sum(open('MARKER', 'w') for _ in 'x')"}
