# expect: FILE:3: joints[0].limits[1]: prismatic limit 1e+09 m is implausible (more than 1 km); limits are in metres
name: arm
joints: [{name: s, type: prismatic, limits: [0, 1e9]}]
fk: {x: s}
