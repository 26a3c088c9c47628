# expect: FILE:4: fk.x: only numbers may appear as literals, found 'a' in "'a' * 3"
name: arm
joints: [a]
fk: {x: "'a' * 3"}
