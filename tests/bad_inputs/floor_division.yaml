# expect: FILE:4: fk.x: operator // is not allowed in 'a // 2'; use numbers, names, + - * / ** and the functions sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: a // 2}
