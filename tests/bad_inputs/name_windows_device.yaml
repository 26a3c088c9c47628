# expect: FILE:2: name: 'nul' is a reserved file name on Windows (CON, NUL, COM1, ...); choose another name
name: nul
joints: [a]
fk: {x: a}
