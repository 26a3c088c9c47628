# expect: FILE:3: joints[0]: 'a\n' is not a valid name; use letters, digits and _ (not starting with a digit, not a Python keyword)
name: arm
joints: ["a\n"]
fk: {x: a}
