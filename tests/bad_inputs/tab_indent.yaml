# expect: FILE:4: malformed YAML: found character '\t' that cannot start any token; indent with spaces, not tabs
name: arm
joints:
	- a
fk: {x: a}
