"""certify subcommands, one per module (see certify.cli)."""
