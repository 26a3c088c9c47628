# expect: FILE:4: fk.x: a comprehension is not allowed in "[open('MARKER', 'w') for _ in [1]]"; use numbers, names, + - * / ** and the functions sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: "[open('MARKER', 'w') for _ in [1]]"}
