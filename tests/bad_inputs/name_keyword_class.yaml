# expect: FILE:2: name: 'class' is not a valid name; use letters, digits and _ (not starting with a digit, not a Python keyword)
name: class
joints: [a]
fk: {x: a}
