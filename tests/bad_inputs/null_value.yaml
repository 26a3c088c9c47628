# expect: FILE:2: name: expected a string, found nothing (null)
name:
joints: [a]
fk: {x: a}
