# expect: FILE:4: fk.x: call of '__import__('os').system' is not allowed in "__import__('os').system('touch MARKER')"; allowed functions: sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: "__import__('os').system('touch MARKER')"}
