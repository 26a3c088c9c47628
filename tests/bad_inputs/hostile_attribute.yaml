# expect: FILE:4: fk.x: attribute access (.) is not allowed in 'a.__class__'; use numbers, names, + - * / ** and the functions sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: a.__class__}
