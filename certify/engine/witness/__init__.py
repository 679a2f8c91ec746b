"""Switching witnesses: long structured endpoint products whose spectral radius > 1 is proved in ball arithmetic.

ball_product (exact rationals to arb balls, products by squaring), schur_cohn (the root test on p(r z)),
radius_proof (the proof), block_search (integer local search on block lengths), structured (the witness),
refutation (search and the refutation frontier).
"""
