# expect: FILE:2: cannot tell the form of this robot file; expected the key 'fk' (FK-expression form), 'convention' (DH form) or 'urdf' (URDF reference)
name: arm
joints: [a]
