# expect: FILE:2: name: 'arm\n' is not a valid name; use letters, digits and _ (not starting with a digit, not a Python keyword)
name: "arm\n"
joints: [a]
fk: {x: a}
