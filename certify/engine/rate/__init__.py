"""Rate-bounded certificates: parameter-dependent Lyapunov functions V(xi, rho) = xi^T P(rho) xi.

Under a declared rate bound |rho_{k+1} - rho_k| <= delta (rho in [rho_L, rho_U]) the loop
xi_{k+1} = A_d(rho_k) xi_k of (augrec), (Ad) is uniformly exponentially stable if P(rho) > 0 on the
interval and the decrease condition

    P(rho) - A_d(rho)^T P(rho') A_d(rho) > 0   for every rho, rho' in [rho_L, rho_U], |rho' - rho| <= delta

holds.  P is affine (P0 + rho P1) or piecewise affine on a grid (continuous, vertex values P_j).
The modules, one concept each:

* ``polynomial`` -- univariate polynomials and polynomial matrices over the rationals;
* ``roots`` -- exact positivity of a rational polynomial on an interval (Sturm sequences, integers only);
* ``parametrisation`` -- P(rho): the grid, the vertex values, the affine piece on each cell;
* ``pieces`` -- the reduction (ratewindow) of the condition to finitely many univariate pieces;
* ``decrease`` -- the matrix polynomial M(rho) = P(rho) - A_d(rho)^T P(rho'(rho)) A_d(rho) of a piece;
* ``check`` -- the exact checker (no solver): LDL^T at each piece's end, a root-free determinant inside;
* ``certificate`` -- the file ``certify.rate/1`` (strict decoding, sha256 over the content);
* ``solve`` -- the Tc-scaled LMIs on whole pieces (cvxpy + Clarabel, Markov-Lukacs form): candidates;
* ``decide`` -- :func:`certify_rate`: refutations, candidate, exact check -> a ``Verdict``;
* ``search`` -- delta_max(rho_U) by bisection on delta with exact checks, and the curve for a figure;
* ``interval`` -- the largest rho_U certified at a fixed delta: the ``rate`` class of ``certify interval``;
* ``slew`` -- the rho rate bound implied by an a-rate limit and an alphahat slew limit (rateslew);
* ``deployed`` -- the rate a declared domain implies and the verdict on its rho box (the audit's ``rate`` item);
* ``figure`` -- the matplotlib figure of delta_max against rho_U.

Only :mod:`certify.engine.rate.check` (pure ``Fraction``/integer arithmetic) decides "valid".
The derivations are in ``derivations/rate.py`` (labels ``ratedecrease``, ``ratewindow``,
``ratepivots``, ``rateslew``); the documentation is ``docs/rate.md``.
"""
