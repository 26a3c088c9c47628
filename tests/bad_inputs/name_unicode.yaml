# expect: FILE:3: joints[0]: 'θ1' is not a valid name; use letters, digits and _ (not starting with a digit, not a Python keyword)
name: arm
joints: [θ1]
fk: {x: cos(θ1)}
