# expect: FILE:6: found 2 YAML documents (separated by '---'); a robot file holds exactly one
name: arm
joints: [a]
fk: {x: a}
---
name: arm2
