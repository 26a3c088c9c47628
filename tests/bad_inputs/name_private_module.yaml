# expect: FILE:2: name: '_helpers' starts with '_'; a robot name must start with a letter
name: _helpers
joints: [a]
fk: {x: a}
