# expect: FILE:3: joints[0].limits: a prismatic joint needs limits: [lower, upper] in metres
name: arm
joints: [{name: s, type: prismatic}]
fk: {x: s}
