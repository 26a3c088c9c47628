# expect: FILE:2: name: YAML tag !robot is not allowed in a robot file
name: !robot arm
joints: [a]
fk: {x: a}
