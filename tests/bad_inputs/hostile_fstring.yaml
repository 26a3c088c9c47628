# expect: FILE:4: fk.x: an f-string is not allowed in 'f\'{open("MARKER", "w")}\''; use numbers, names, + - * / ** and the functions sin, cos, tan, asin, acos, atan, atan2, sqrt, exp, log
name: arm
joints: [a]
fk: {x: "f'{open(\"MARKER\", \"w\")}'"}
