"""THE trust-critical list: every function whose result ends up in a verdict or a printed proved bound.

One entry per certificate kind (plus the shared core).  An entry names the modules, the functions of
each module that are on the list (``ALL`` = every function mutmut can mutate, minus ``except_``, each
exclusion with its reason), and the test files that protect them.  From this list:

* ``make mutation`` (tests/mutation_run.py) builds the mutant-name globs it hands to mutmut, runs
  them, prints the score over exactly these functions and lists every survivor, and fails on a
  survivor that docs/testing.md does not judge equivalent;
* tests/test_mutation_guard.py checks that pyproject's ``[tool.mutmut]`` ``only_mutate`` and test
  selection contain every module and test file named here, that every kind of
  ``certify.engine.kinds.KINDS`` has an entry (or is named in ``PENDING_KINDS``), and that every entry
  has at least one hand-picked mutant in its guard table.

Adding a certificate kind: one ``Kind(...)`` entry in ``KINDS`` below (see docs/testing.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field

ALL = ("*",)


@dataclass(frozen=True)
class Module:
    path: str  # e.g. "certify/engine/linalg.py"
    only: tuple[str, ...] = ALL  # functions on the list ("Class.method" for methods); ALL = every one
    except_: dict[str, str] = field(default_factory=dict)  # function -> why it cannot change a proved result


@dataclass(frozen=True)
class Kind:
    name: str  # the certificate schema, or "core" for what every kind shares
    modules: tuple[Module, ...]
    tests: tuple[str, ...]  # the test files that protect these modules (mutmut runs these)


CORE = Kind(
    "core",
    modules=(
        Module("certify/engine/linalg.py"),  # exact LDL^T, rigorous lambda_min lower bounds
        Module(
            "certify/numbers.py",
            except_={
                "finite_float": "floats for the numerical (non-certifying) code paths only",
                "format_value": "nearest rounding for estimates; documented never to print a bound",
                "_shown": "the text of an error message",
                "short_text": "readable names of parameters in reports; exactness is tested, no bound goes through it",
            },
        ),
        Module(
            "certify/derived.py",
            only=("A_d_entries", "frozen_jury", "cubic_jury", "forcing_B", "g_of_residuals", "iss_gain_squared"),
        ),  # the rest feeds the simulator, not a verdict
        Module("certify/verdict.py"),
        Module(
            "certify/auditing/checklist.py",
            except_={
                "format_table": "terminal layout of the checklist; the verdict is decide()'s",
                "CheckResult.as_json": "serialisation of an item for reports",
                "CheckResult._summary": "debug representation",
            },
        ),
        # frozen_upper_float (lru_cached, so never one of mutmut's functions) is off the list too: a float estimate of
        # the frozen end that caps the interval searches (every end they report is verified exactly) and fills the
        # sweep's float frozen_limit column; the printed frozen interval is frozen_interval's closed form, which is on it
        Module(
            "certify/engine/frozen.py",
            except_={
                "spectral_radius": "float diagnostic; documented never to decide (the exact Jury test does)",
                "_jury_polynomials": "the Jury polynomials frozen_upper_float takes float roots of (as frozen_upper_float)",
            },
        ),
        Module("certify/engine/switching.py"),  # the witness and threshold data a refutation prints (JSON)
        # the one switching-refutation path (ball arithmetic): the product, Schur-Cohn, the radius proof, the re-check
        Module(
            "certify/engine/witness/ball_product.py",
            except_={
                "working_precision": "the precision context; too few bits leave Schur-Cohn undecided, never wrong",
                "shortest_decimal": "chooses which short r to try; whatever r, the Schur-Cohn test proves it or not",
            },
        ),
        Module("certify/engine/witness/schur_cohn.py"),
        Module(
            "certify/engine/witness/radius_proof.py",
            except_={
                "radius_estimate": "approximate eigenvalues: a hint that chooses which r to try",
                "growth_estimate": "as radius_estimate, per step",
                "_moderate": "the hint's midpoint as a Fraction (chooses r)",
                "_float": "the estimate printed beside the proved radius",
            },
        ),
        Module(
            "certify/engine/witness/structured.py",
            except_={
                "StructuredWitness.from_json": "strict reading of a witness file; what it reads is re-proved",
                "confirm_witness_json": "from_json then confirm_witness (on the list)",
            },
        ),
        # not on the list: the float search (witness/block_search.py, witness/refutation.py) ranks candidates;
        # every candidate goes through the ball proof, so a mutant there can only find fewer or other *proved* witnesses
        Module(
            "certify/engine/contraction.py", only=("proved_iss_constant", "g_bar", "ultimate_bound", "_upper", "_rho")
        ),
        # not on the list: best_gamma / best_iss / IssProblem choose which P to prove (a solver search);
        # the number they report is the exact verification's proved bound (guarded by hand-picked mutants)
        Module(
            "certify/engine/supplied.py",
            except_={
                "rounding_sensitivity": "first-order float estimates of the printing rounding, printed as estimates",
                "_min_eigvec": "float eigenvector for rounding_sensitivity",
                "MatrixAudit.to_json": "serialisation; the verdict is verification.valid",
                "paper_claims": "the paper's printed strings, read from the shipped file",
            },
        ),
    ),
    tests=(
        "tests/test_certificate_fields.py",  # the one unknown-field rule, every kind
        "tests/test_adversarial_linalg.py",
        "tests/test_adversarial_verify.py",
        "tests/test_adversarial_bounds.py",
        "tests/test_adversarial_frozen.py",
        "tests/test_adversarial_switching.py",
        "tests/test_refutation_proof.py",
        "tests/test_adversarial_verdict.py",
        "tests/test_exact.py",
        "tests/test_numbers.py",
        "tests/test_necessary.py",
        "tests/test_checklist.py",
        "tests/test_system.py",
        "tests/test_contraction.py",
        "tests/test_paper_audit.py",
    ),
)

KINDS: tuple[Kind, ...] = (
    CORE,
    Kind(
        "certify.certificate/1",  # the common quadratic certificate of Theorem 1
        modules=(
            Module("certify/engine/exact.py"),
            Module(
                "certify/engine/certificate.py",
                except_={
                    "Certificate.P_float": "float copy of P for solvers and plots",
                    "Certificate._summary": "debug representation (hash prefix)",
                    "Certificate.dump": "atomic file writing (certify.atomic), tested by tests/test_atomic.py",
                    "dump": "alias of Certificate.dump",
                    "rationalize": "rounds a solver's float P to a candidate; the exact check decides",
                    "rationalize_symmetric": "as rationalize",
                    "_jsonable": "serialisation of the informative meta block (not hashed, not verified)",
                    "_plain_numbers": "as _jsonable, on reading",
                },
            ),
            Module("certify/engine/decide.py"),
            Module("certify/engine/registry.py"),  # schema -> kind: the dispatch of certify verify
            Module(
                "certify/engine/kind.py",
                except_={
                    "Kind._summary": "the repr of a kind, no verdict",
                    "_default_lines": "printed lines of a verification, not its verdict",
                },
            ),
        ),
        tests=(
            "tests/test_certificate_fields.py",
            "tests/test_certificate.py",
            "tests/test_verify_cli.py",
            # the Kind protocol and the registry through every kind (a partial mutmut run found the 242 mutants of
            # certify/engine/kind.py reached by no test of the files above)
            "tests/test_registry.py",
        ),
    ),
    Kind(
        "certify.polynomial/1",  # homogeneous polynomial (SOS) V: JSR of the endpoint set < gamma
        modules=(
            Module("certify/engine/sos/check.py"),  # the exact checker: basis, T invertible, Q > 0, identities, S_i > 0
            Module(
                "certify/engine/sos/certificate.py",
                except_={
                    "PolynomialCertificate.dump": "atomic file writing (certify.atomic), tested by tests/test_atomic.py",
                    "dump": "alias of PolynomialCertificate.dump",
                },
            ),
            Module(
                "certify/engine/sos/polynomial.py",
                except_={
                    "substitution_matrix": "the linear map of the SOS solver's constraints (sos/solve.py): candidates only",
                    "coefficient_vector": "used by no checker (solver-side helper)",
                },
            ),  # monomial_basis and _groups are lru_cached (mutmut skips them): guarded by hand-picked mutants
            Module("certify/engine/sos/gram.py", only=("decrease_form", "gram_mismatch")),
            # not on the list: project_gram (rounds a solver's Gram matrix onto the identity: a candidate) and
            # gram_product (builds the lifted candidate of sos/lift.py); the checker re-derives both identities
            Module("certify/engine/sos/coordinates.py", only=("inverse", "transform")),
            # not on the list: identity / exact_matrix build candidates' coordinates, dyadic_balancing is a float hint;
            # whatever T a file holds, the checker inverts it exactly and fails on a singular one
        ),
        tests=(
            "tests/test_certificate_fields.py",
            "tests/test_adversarial_sos.py",
            "tests/test_sos_certificate.py",
            "tests/test_sos_polynomial.py",
        ),
    ),
    Kind(
        "certify.convex/1",  # sos-convex polynomial norm: level sets invariant for every rho of the interval
        modules=(
            Module("certify/engine/convex/check.py"),  # Q > 0, the Hessian identity and H > 0, every vertex
            Module(
                "certify/engine/convex/certificate.py",
                except_={
                    "ConvexCertificate.dump": "atomic file writing (certify.atomic), tested by tests/test_atomic.py",
                },
            ),
            Module("certify/engine/convex/hessian.py"),  # the exact Hessian form the identity is checked against
        ),
        tests=("tests/test_certificate_fields.py", "tests/test_convex_exact.py", "tests/test_convex_certificate.py"),
    ),
    Kind(
        "certify.convex-region/1",  # the unit ball of a convex norm: invariant, unsaturated, with steps, jumps, dwell
        modules=(
            Module(
                "certify/engine/convex/region_check.py",
                except_={
                    "describe": "the text of the claims for reports; the claims themselves are checked",
                    "_float_seed": "where dwell_samples' exact search starts (a float estimate); from any start it ends "
                    "at the same least N (tested from seeds far below and above)",
                    "ConvexRegionCheck.to_json": "serialisation of the check for reports; the verdict is .valid",
                },
            ),
            Module(
                "certify/engine/convex/region_certificate.py",
                except_={
                    "ConvexRegionCertificate.dump": "atomic file writing (certify.atomic), tested by tests/test_atomic.py",
                    "ConvexRegionCertificate.lyapunov_float": "float V for the simulator's adversaries (evidence only)",
                    "load": "file reading; loads/from_json are on the list",
                },
            ),
            Module("certify/engine/convex/bounds.py"),  # exact SOS bounds of a linear form over {V <= 1}
            Module("certify/engine/convex/roots.py"),  # integer n-th roots: the claims' N = V^(1/2d)
            # the deployed loop's use of it: valid only by the check, the verdict and the audit items need the dwell
            # their properties (ConvexRegion.valid / .certificate / .dwell_proved, DeployedLoopResult.convex_certificate)
            # are decorated, so guard rows only; the sentences are re-derived by tests/test_printed_claims.py
            Module("certify/deployed_convex.py", only=()),
            Module("certify/application/deployed_loop.py", only=()),
            Module("certify/cli/region.py", only=("_verdict",)),
            Module("certify/auditing/items.py", only=("_convex_saturation", "_convex_regimes")),
        ),
        tests=(
            "tests/test_certificate_fields.py",
            "tests/test_convex_region.py",
            "tests/test_convex_exact.py",
            "tests/test_deployed_convex.py",
        ),
    ),
    Kind(
        "certify.rate/1",  # parameter-dependent P(rho) under |rho_{k+1} - rho_k| <= delta
        modules=(
            Module("certify/engine/rate/check.py"),  # P_j > 0 at the grid, M(rho) > 0 on every piece
            Module("certify/engine/rate/roots.py"),  # Sturm sequences in integers: det M root-free on a piece
            Module(
                "certify/engine/rate/polynomial.py",
                except_={
                    "degree": "used by no checker (a reading helper)",
                },
            ),
            Module(
                "certify/engine/rate/pieces.py",
                except_={
                    "DecreasePiece.describe": "the text of a failure reason (rho' as text)",
                    "DecreasePiece.to_json": "serialisation of a piece for reports; the checker uses lo, hi, slope, offset",
                },
            ),
            Module(
                "certify/engine/rate/decrease.py",
                except_={
                    "decrease_at": "M at one exact pair, for tests and float samples; the checker uses decrease_matrix",
                },
            ),
            Module(
                "certify/engine/rate/definite.py",
                except_={
                    "margin_candidates": "float samples choosing which margin t to try; every t is proved by positive_definite_on",
                },
            ),
            Module(
                "certify/engine/rate/parametrisation.py",
                except_={
                    "Parametrisation.at": "P at one point, for decrease_at and restricted (search side); the checker uses on_cell",
                    "Parametrisation.restricted": "sub-interval restriction used by the delta_max search; re-checked exactly",
                    "Parametrisation.affine_form": "used by no checker",
                    "uniform_grid": "the solver's grid proposal (rate/solve.py); a file's grid is validated and checked as given",
                    "vertex_weights": "interpolation weights of the solver's constraints (rate/solve.py)",
                },
            ),
            Module(
                "certify/engine/rate/certificate.py",
                except_={
                    "RateCertificate.dump": "atomic file writing (certify.atomic), tested by tests/test_atomic.py",
                    "RateCertificate.__repr__": "debug representation (hash prefix)",
                },
            ),
        ),
        tests=(
            "tests/test_certificate_fields.py",
            "tests/test_adversarial_rate.py",
            "tests/test_rate_exact.py",
            "tests/test_rate_certificate.py",
        ),
    ),
    Kind(
        "certify.region/1",  # invariant, unsaturated ellipsoid of the deployed loop, with step, jump and dwell claims
        modules=(
            Module(
                "certify/engine/region/certificate.py",
                except_={
                    "RegionCertificate.dump": "atomic file writing (certify.atomic), tested by tests/test_atomic.py",
                    "RegionCertificate.P_float": "float copy of P for plots and the simulator",
                },
            ),
            Module(
                "certify/engine/region/ellipsoid.py"
            ),  # Lyapunov, contraction, corner Schur complements (exact LDL^T)
            Module(
                "certify/engine/region/dwell.py", only=("jump_norms", "jump_mass_bound", "dwell_holds", "dwell_samples")
            ),
            # not on the list: the dwell theorem's report (dwell_theorem, residual_level, comparison_bound, the
            # envelope) is not what check() decides; check() re-derives the dwell claim with the four above;
            # _float_seed only says where dwell_samples' exact search starts (pow_upper(g2, n) does not increase
            # with n, so the least N that dwell_holds is found from any start)
            Module(
                "certify/engine/region/domain.py",
                except_={
                    "rho_box": "the box of a CLI domain (region/clip.py); check() compares the file's box with Domain.rho_box",
                    "Domain.with_clip": "the clip search (region/clip.py, tradeoff.py); a file's domain is checked as given",
                },
            ),  # the properties rho_box, s_range, d_abs_max, x2_rest_max are decorated: mutmut skips them
            Module(
                "certify/engine/rational.py",
                except_={
                    "pow_lower": "used by no checker",
                },
            ),
            Module(
                "certify/derived.py",
                only=("action_per_gain", "reference_step_direction", "regime_jump_direction", "action_jump_direction"),
            ),  # (cornerbound), (reststep), (jumpdir)
        ),
        tests=(
            "tests/test_certificate_fields.py",  # the one unknown-field rule, every kind
            "tests/test_adversarial_region.py",
            "tests/test_region.py",
            "tests/test_region_saturation.py",
            "tests/test_dwell.py",
        ),
    ),
    Kind(
        "certify.jsr_polytope/1",  # JSR = lambda exactly: an eigenvector of a product + an invariant polytope in Q(lambda)
        modules=(
            Module(
                "certify/engine/polytope/algebraic.py",  # lambda isolated by Sturm (rate/roots.py), exact bisection
                except_={
                    "RealAlgebraic.to_float": "lambda as a float for the search side and display, never a decision",
                    "is_irreducible": "whether q is minimal (FLINT): reported, decides nothing (the proof holds for any q)",
                    "polynomial_text": "the text of q for people; the checker reads the coefficients",
                    "with_precision": "sets the working precision of balls that are rigorous at every precision",
                },
            ),
            Module(
                "certify/engine/polytope/field.py",  # Q[x]/(q): sums, products, checked inverses, signs by balls
                except_={
                    "NumberField.__repr__": "debug representation",
                    "NumberField.to_float": "values as floats for the LP of the search side, never a decision",
                },
            ),
            Module(
                "certify/engine/polytope/norm.py",  # A_i v_j = c sum_k c_ijk v_k, sum_k |c_ijk| <= 1, V spans R^n
                except_={"InvarianceCheck.to_json": "serialisation of a check for reports; the verdict is .valid"},
            ),
            Module("certify/engine/jsr/polytope_check.py"),  # lower bound by the eigenvector, upper by the norm
            Module(
                "certify/engine/jsr/polytope_certificate.py",
                except_={
                    "JsrPolytopeCertificate.dump": "atomic file writing (certify.atomic), tested by tests/test_atomic.py",
                    "JsrPolytopeCertificate.__repr__": "debug representation (hash prefix)",
                },
            ),
        ),
        tests=(
            "tests/test_certificate_fields.py",
            "tests/test_adversarial_jsr_polytope.py",
            "tests/test_polytope_norm.py",
        ),
    ),
)

#: Kinds of certify.engine.kinds.KINDS not yet on the list (first pass: other engineers are adding them).
#: Moving one to KINDS above is the whole job; the guard test refuses a kind that is in neither.
PENDING_KINDS: dict[str, str] = {}


def modules() -> list[Module]:
    return [m for kind in KINDS for m in kind.modules]


def test_files() -> list[str]:
    seen: list[str] = []
    for kind in KINDS:
        seen += [t for t in kind.tests if t not in seen]
    return seen


def mutatable_functions(path: str, source: str) -> list[str]:
    """The functions of a module that mutmut 3 mutates: undecorated (or @staticmethod / @classmethod)
    top-level functions and methods ("Class.method"); mutmut leaves other decorated functions alone."""
    import ast

    def plain(node) -> bool:
        if not node.decorator_list:
            return True
        return (
            len(node.decorator_list) == 1
            and isinstance(node.decorator_list[0], ast.Name)
            and node.decorator_list[0].id in ("staticmethod", "classmethod")
        )

    out = []
    for node in ast.parse(source, path).body:
        if isinstance(node, ast.FunctionDef) and plain(node):
            out.append(node.name)
        elif isinstance(node, ast.ClassDef):
            out += [f"{node.name}.{m.name}" for m in node.body if isinstance(m, ast.FunctionDef) and plain(m)]
    return out


def critical_functions(module: Module, source: str) -> list[str]:
    available = mutatable_functions(module.path, source)
    chosen = available if module.only == ALL else [f for f in module.only]
    missing = [f for f in chosen if f not in available]
    if missing:
        raise ValueError(f"{module.path}: {missing} are on the trust-critical list but not mutatable functions of it")
    stale = [f for f in module.except_ if f not in available]
    if stale:
        raise ValueError(f"{module.path}: exclusions {stale} name no function of it")
    return [f for f in chosen if f not in module.except_]


def mutant_glob(path: str, function: str) -> str:
    """mutmut 3's name pattern for the mutants of one function (methods: xǁClassǁmethod)."""
    dotted = path[:-3].replace("/", ".")
    if "." in function:
        cls, method = function.split(".")
        return f"{dotted}.xǁ{cls}ǁ{method}__mutmut_*"
    return f"{dotted}.x_{function}__mutmut_*"
