# expect: FILE:4: parameters: YAML tag !!python/object:collections.OrderedDict is not allowed in a robot file
name: arm
joints: [a]
parameters: !!python/object:collections.OrderedDict {L: 1}
fk: {x: a}
