# expect: FILE:3: joints[0]: '_x0' is reserved for the generated code; choose another name
name: arm
joints: [_x0]
fk: {x: cos(_x0)}
