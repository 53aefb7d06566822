"""Subcommands of the ``mmplan`` CLI, one module each with ``add_parser`` and ``run``.

A module registers itself by being listed in :data:`COMMAND_MODULES`; ``add_parser(sub)``
adds its argparse subparser and ``run(args) -> int`` returns the exit status.
"""

COMMAND_MODULES = (
    "run",
    "validate",
    "compare",
    "plot",
    "view",
    "mount",
    "info",
    "export",
    "example",
    "vibration",
    "sweep",
    "collisions",
)
