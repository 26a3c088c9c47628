# expect: FILE:4: fk.x: unpacking (*) is not allowed in "sin(*[open('MARKER', 'w')])"; use numbers, names, + - * / ** and the functions sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: "sin(*[open('MARKER', 'w')])"}
