"""Affine families with answers known independently of certify (issue 19): block-diagonal systems of known blocks.

For a block-diagonal A(rho) = diag(A_1(rho), A_2(rho), ...), everything the tests compare splits by blocks:

* frozen set: the intersection of the blocks' frozen sets (the eigenvalues are the blocks' eigenvalues);
* common quadratic reach: the smallest of the blocks' reaches -- a block-diagonal P of the blocks' P works, and the
  diagonal block P_11 of any valid P certifies block 1 (a principal submatrix of P - A^T P A is P_11 - A_1^T P_11 A_1);
* JSR of the vertex set: the largest of the blocks' JSRs; a product's spectral radius: the largest of its blocks'.

The blocks:

* ``rotation(r0, r1)``: (r0 + rho r1) R with the exact rotation R = [[3/5, -4/5], [4/5, 3/5]] (R^T R = I): Schur iff
  |r0 + rho r1| < 1; P = I certifies every interval inside that set (P - A^T A = (1 - r^2) I); JSR = max |r|;
* ``scalar(d0, d1)``: d0 + rho d1, Schur iff |d0 + rho d1| < 1;
* ``golden(alpha, width, start)``: A(start) = alpha [[1, 1], [0, 1]], A(start + width) = alpha [[1, 0], [1, 1]], both
  Schur for alpha < 1 (eigenvalue alpha), whose product has spectral radius alpha^2 phi^2 (phi the golden ratio) and
  whose JSR is alpha phi (Jungers 2009): for alpha = 13/20 the two vertices are Schur and the switching diverges.
  With s = (rho - start)/width, A = alpha [[1, 1 - s], [s, 1]]: eigenvalues alpha (1 +- sqrt(s (1 - s))), so
  A is Schur iff s^2 - s + 1 < 1/alpha^2, i.e. s in ((1 - q)/2, (1 + q)/2), q = sqrt(4/alpha^2 - 3);
* the paper's loop A_d(rho) of (Ad) (``SampledSystem.paper().affine()``): its numbers come from the paper path.
"""

from __future__ import annotations

import math
from fractions import Fraction as F

from certify.engine.affine import AffineSystem
from certify.engine.system import SampledSystem

COS, SIN = F(3, 5), F(4, 5)
PHI = (1 + math.sqrt(5)) / 2


def blockdiag(*blocks):
    n = sum(len(M) for M in blocks)
    out = [[F(0)] * n for _ in range(n)]
    k = 0
    for M in blocks:
        for i, row in enumerate(M):
            for j, x in enumerate(row):
                out[k + i][k + j] = F(x)
        k += len(M)
    return out


def rotation(r0, r1):
    R = [[COS, -SIN], [SIN, COS]]
    return [[F(r0) * x for x in row] for row in R], [[F(r1) * x for x in row] for row in R]


def scalar(d0, d1):
    return [[F(d0)]], [[F(d1)]]


def golden(alpha, width=F(1), start=F(0)):
    a, w, s0 = F(alpha), F(width), F(start)
    # A(rho) = a [[1, 1 - s], [s, 1]] with s = (rho - s0)/w = rho/w - s0/w
    A0 = [[a, a * (1 + s0 / w)], [-a * s0 / w, a]]
    A1 = [[F(0), -a / w], [a / w, F(0)]]
    return A0, A1


def golden_frozen_ends(alpha, width=1.0, start=0.0):
    q = math.sqrt(4 / float(alpha) ** 2 - 3)
    return start + width * (1 - q) / 2, start + width * (1 + q) / 2


def family(*blocks, **hints) -> AffineSystem:
    return AffineSystem(blockdiag(*(b[0] for b in blocks)), blockdiag(*(b[1] for b in blocks)), **hints)


ALPHA = F(13, 20)
#: 4 states: a rotation block (Schur for rho in (-6, 2)) and the golden pair on [0, 1] (Schur on its frozen set
#: ((1 - q)/2, (1 + q)/2) = (-0.7716, 1.7716), q = sqrt(1093)/13; switching on [0, 1] diverges, JSR = 13/20 phi)
FOUR_BLOCKS = (rotation(F(1, 2), F(1, 4)), golden(ALPHA))
FOUR = family(*FOUR_BLOCKS, states=("x1", "x2", "y1", "y2"), name="rotation + golden pair")
FOUR_FROZEN = golden_frozen_ends(ALPHA)
FOUR_JSR_01 = float(ALPHA) * PHI  # JSR on [0, 1]: the golden block's (the rotation block's is 3/4)


def paper_block():
    paper = SampledSystem.paper().affine()
    return paper.A0, paper.A1


#: 6 states: the paper's loop, a rotation block (Schur for rho < 110) and a scalar (Schur for -90 < rho < 270); the
#: frozen set from rho = 0.1 up is the paper's (0, 100.9); the quadratic reach from 0.1 is the paper's (66.48), and
#: the paper block's switching witness refutes from 100.46 (README)
SIX_BLOCKS = (paper_block(), rotation(F(1, 2), F(1, 220)), scalar(F(-1, 2), F(1, 180)))
SIX = family(*SIX_BLOCKS, states=("e", "w", "w_prev", "x1", "x2", "z"), name="paper loop + rotation + scalar")
