"""Audit specifications shipped with certify; paper.toml is the embedded default."""
