"""The deployed loop: rho coverage by the output clip, the regional (no-saturation) certificate, dwell time.

domain (the declared operating domain), clip (coverage by construction), ellipsoid (exact corner and
Schur helpers), lmi (the regional LMIs), certificate (the file ``certify.region/1`` and its exact
checker), tradeoff (step and jump against the clip box), dwell (the dwell-time theorem).
"""
