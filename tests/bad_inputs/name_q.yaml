# expect: FILE:3: joints[0]: 'q' is reserved for the generated code; choose another name
name: arm
joints: [q]
fk: {x: cos(q)}
