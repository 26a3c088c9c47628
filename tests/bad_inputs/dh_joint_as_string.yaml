# expect: FILE:4: joints[0]: expected a mapping with name, type and the DH fields
name: arm
convention: standard
joints: [j1]
