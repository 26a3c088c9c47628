# expect: FILE:4: fk.x: call of '().__class__.__bases__[0].__subclasses__' is not allowed in '().__class__.__bases__[0].__subclasses__()'; allowed functions: sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: "().__class__.__bases__[0].__subclasses__()"}
