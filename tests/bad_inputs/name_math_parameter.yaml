# expect: FILE:4: parameters.math: 'math' is reserved for the generated code; choose another name
name: arm
joints: [a]
parameters: {math: 1}
fk: {x: a}
