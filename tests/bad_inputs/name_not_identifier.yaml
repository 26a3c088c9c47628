# expect: FILE:3: joints[0]: '1st' is not a valid name; use letters, digits and _ (not starting with a digit, not a Python keyword)
name: arm
joints: [1st]
fk: {x: 1}
