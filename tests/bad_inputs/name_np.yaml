# expect: FILE:2: name: 'np' is reserved for the generated code; choose another name
name: np
joints: [a]
fk: {x: a}
