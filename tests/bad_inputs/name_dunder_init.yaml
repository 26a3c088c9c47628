# expect: FILE:2: name: '__init__' starts with '_'; a robot name must start with a letter
name: __init__
joints: [a]
fk: {x: a}
