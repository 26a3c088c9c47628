# expect: FILE:2: name: '../evil' is not a valid name; use letters, digits and _ (not starting with a digit, not a Python keyword)
name: ../evil
joints: [a]
fk: {x: a}
