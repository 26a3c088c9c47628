# expect: FILE:4: file is not UTF-8 text (byte 0xe9 in column 17); save it as UTF-8
name: arm
joints: [a]
description: café arm
fk: {x: a}
