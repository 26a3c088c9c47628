# expect: FILE:4: fk.x: expression is empty
name: arm
joints: [a]
fk: {x: "  "}
