# expect: FILE:4: fk.x: call of 'lambda: __import__('os')' is not allowed in "(lambda: __import__('os'))()"; allowed functions: sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: "(lambda: __import__('os'))()"}
