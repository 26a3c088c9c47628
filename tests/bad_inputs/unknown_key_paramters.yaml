# expect: FILE:4: paramters: unknown key 'paramters' (did you mean 'parameters'?); expected one of: description, fk, joints, name, parameters, points
name: arm
joints: [a]
paramters: {L: 1}
fk: {x: L*cos(a)}
