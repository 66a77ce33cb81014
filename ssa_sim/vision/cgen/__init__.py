"""The C99 export of a tree and the features it tests, bit-exact with the numpy backend.

export.py     generate_c(tree): the complete C file (walk, peeled path, per-frame splits)
plan.py       which intermediates the features need; each node's test as C (integer keys, lazy blocks)
planes.py     C of each whole-image float feature plane 1-34
flight.py     C of the flight features 35-70
render.py     render(plan, walk): the file, from templates/*.c (package data) and the pieces above
source.py     reading the templates; exact float literals
compile.py    compile_shared: cc with contraction off, cached by content
csegmenter.py CSegmenter: the compiled library through ctypes
"""
