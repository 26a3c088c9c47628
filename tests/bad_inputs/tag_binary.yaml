# expect: FILE:4: description: YAML tag !!binary is not allowed in a robot file
name: arm
joints: [a]
description: !!binary aGVsbG8=
fk: {x: a}
