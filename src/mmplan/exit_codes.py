"""Exit status of the ``mmplan`` program, one table for the CLI, its commands and the
viewer: 0 success, 1 an unexpected error (a meshcat server that died while serving),
2 invalid input, 3 a run that diverged or hit a singularity (its files are still
written), ``128 + N`` a run ended by signal N (130 SIGINT, 143 SIGTERM, 129 SIGHUP)."""

EXIT_OK = 0
EXIT_ERROR = 1
EXIT_INVALID = 2
EXIT_DIVERGED = 3
#: Added to the signal number of a run ended by a stop signal.
EXIT_SIGNAL_BASE = 128
