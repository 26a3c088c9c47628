# expect: FILE:2: name: 'numpy' is a module the generated code imports; <out>/numpy.py could be imported in its place - choose another name
name: numpy
joints: [a]
fk: {x: a}
