"""The ``certify`` command line: one module per subcommand, dispatched by :mod:`certify.cli.main`."""
