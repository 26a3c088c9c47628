# expect: FILE:4: fk.x: a comparison is not allowed in 'a < 1'; use numbers, names, + - * / ** and the functions sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: a < 1}
