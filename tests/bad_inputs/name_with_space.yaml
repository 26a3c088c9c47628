# expect: FILE:2: name: 'my arm' is not a valid name; use letters, digits and _ (not starting with a digit, not a Python keyword)
name: my arm
joints: [a]
fk: {x: a}
