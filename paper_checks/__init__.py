"""Claims of the paper, reproduced or explained (see certify paper-check)."""
