# expect: FILE:2: name: name is 65 characters long; at most 64 are allowed
name: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa
joints: [a]
fk: {x: a}
