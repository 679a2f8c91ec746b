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
        Module("certify/numbers.py", except_={
            "finite_float": "floats for the numerical (non-certifying) code paths only",
            "format_value": "nearest rounding for estimates; documented never to print a bound",
            "_shown": "the text of an error message",
            "short_text": "readable names of parameters in reports; exactness is tested, no bound goes through it",
        }),
        Module("certify/derived.py", only=("A_d_entries", "frozen_jury", "cubic_jury", "forcing_B", "g_of_residuals",
                                           "iss_gain_squared")),  # the rest feeds the simulator, not a verdict
        Module("certify/verdict.py"),
        Module("certify/auditing/checklist.py", except_={
            "format_table": "terminal layout of the checklist; the verdict is decide()'s",
            "CheckResult.as_json": "serialisation of an item for reports",
            "CheckResult.__repr__": "debug representation",
        }),
        Module("certify/engine/frozen.py", except_={
            "spectral_radius": "float diagnostic; documented never to decide (the exact Jury test does)",
        }),
        Module("certify/engine/switching.py", only=("SwitchingWitness.to_json", "_exact_power", "exact_product",
                                                    "confirm_witness", "RefutationThreshold.to_json",
                                                    "refutation_threshold", "refutation_threshold_lower")),
        # not on the list: refute_switching / _block_lengths rank float candidates; every candidate goes
        # through confirm_witness, so a mutant there can only find fewer or other *proved* witnesses
        Module("certify/engine/contraction.py", only=("proved_iss_constant", "g_bar", "ultimate_bound", "_upper", "_rho")),
        # not on the list: best_gamma / best_iss / IssProblem choose which P to prove (a solver search);
        # the number they report is the exact verification's proved bound (guarded by hand-picked mutants)
        Module("certify/engine/supplied.py", except_={
            "rounding_sensitivity": "first-order float estimates of the printing rounding, printed as estimates",
            "_min_eigvec": "float eigenvector for rounding_sensitivity",
            "MatrixAudit.to_json": "serialisation; the verdict is verification.valid",
            "paper_claims": "the paper's printed strings, read from the shipped file",
        }),
    ),
    tests=(
        "tests/test_adversarial_linalg.py", "tests/test_adversarial_verify.py", "tests/test_adversarial_bounds.py",
        "tests/test_adversarial_frozen.py", "tests/test_adversarial_switching.py", "tests/test_adversarial_verdict.py",
        "tests/test_exact.py", "tests/test_numbers.py", "tests/test_necessary.py", "tests/test_checklist.py",
        "tests/test_system.py", "tests/test_contraction.py", "tests/test_paper_audit.py",
    ),
)

KINDS: tuple[Kind, ...] = (
    CORE,
    Kind(
        "certify.certificate/1",  # the common quadratic certificate of Theorem 1
        modules=(
            Module("certify/engine/exact.py", except_={
                "ExactVerification._repr_markdown_": "notebook rendering of repr(), which is on the list",
            }),
            Module("certify/engine/certificate.py", except_={
                "Certificate.P_float": "float copy of P for solvers and plots",
                "Certificate.__repr__": "debug representation (hash prefix)",
                "Certificate.dump": "atomic file writing (certify.atomic), tested by tests/test_atomic.py",
                "dump": "alias of Certificate.dump",
                "rationalize": "rounds a solver's float P to a candidate; the exact check decides",
                "rationalize_symmetric": "as rationalize",
                "_jsonable": "serialisation of the informative meta block (not hashed, not verified)",
                "_plain_numbers": "as _jsonable, on reading",
            }),
            Module("certify/engine/decide.py", except_={
                "CertifyResult._repr_markdown_": "notebook rendering of repr(), which is on the list",
            }),
            Module("certify/engine/kinds.py"),
        ),
        tests=("tests/test_certificate.py", "tests/test_verify_cli.py"),
    ),
)

#: Kinds of certify.engine.kinds.KINDS not yet on the list (first pass: other engineers are adding them).
#: Moving one to KINDS above is the whole job; the guard test refuses a kind that is in neither.
PENDING_KINDS = {
    "certify.polynomial/1": "SOS certificates (certify/engine/sos*): in progress, not yet on the list",
    "certify.region/1": "regional certificates (certify/engine/region*): in progress, not yet on the list",
    "certify.rate/1": "rate-bounded certificates (certify/engine/rate*): in progress, not yet on the list",
}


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
        return (len(node.decorator_list) == 1 and isinstance(node.decorator_list[0], ast.Name)
                and node.decorator_list[0].id in ("staticmethod", "classmethod"))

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
