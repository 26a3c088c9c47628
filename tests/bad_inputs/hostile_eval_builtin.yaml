# expect: FILE:4: fk.x: call of 'eval' is not allowed in "eval('open(1)') + exec('open(2)') + open('MARKER', 'w')"; allowed functions: sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: "eval('open(1)') + exec('open(2)') + open('MARKER', 'w')"}
