# expect: FILE:4: fk.x: YAML tag !!python/object/apply:os.system is not allowed in a robot file
name: arm
joints: [a]
fk: {x: !!python/object/apply:os.system ["touch MARKER"]}
