# expect: FILE:4: fk.x: a subscript ([...]) is not allowed in 'a[0]'; use numbers, names, + - * / ** and the functions sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: "a[0]"}
