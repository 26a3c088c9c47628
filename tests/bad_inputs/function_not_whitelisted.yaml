# expect: FILE:4: fk.x: call of 'sinh' is not allowed in 'sinh(a)'; allowed functions: sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: sinh(a)}
