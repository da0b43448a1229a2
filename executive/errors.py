"""Errors and exit codes shared by the command line and the daemon."""

EXIT_OK, EXIT_INPUT, EXIT_HELP, EXIT_FAILED = 0, 2, 3, 4


class InputError(Exception):
    """Bad input from the user: printed on stderr, exit code 2; says what was wrong and what is valid."""
