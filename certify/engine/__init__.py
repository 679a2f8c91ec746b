"""Everything that decides a verdict: solvers propose (:mod:`.lmi`), :mod:`.exact` proves, :mod:`.decide` turns a
proof or a witness into a :class:`certify.verdict.Verdict`.  See ``docs/architecture.md``."""
