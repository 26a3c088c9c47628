# expect: FILE:2: name: YAML tag !!python/name:os.system is not allowed in a robot file
name: !!python/name:os.system
joints: [a]
fk: {x: a}
