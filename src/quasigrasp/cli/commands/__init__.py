"""The subcommands of ``quasigrasp``, one module each (imported only when run, see
:data:`quasigrasp.cli.COMMANDS`)."""
