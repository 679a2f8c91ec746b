"""Joint spectral radius of any finite set of rational matrices: a proved enclosure [lower, upper].

matrix_set (the input), file (the ``certify jsr`` input format), bounds (upper-bound strategies),
enclosure (lower by a proved witness product, upper by an exactly verified scaled certificate).
"""
