# expect: FILE:4: fk.x: an assignment (:=) is not allowed in '(b := a) + b'; use numbers, names, + - * / ** and the functions sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: "(b := a) + b"}
