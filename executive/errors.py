"""One error tree and the exit codes shared by the command line and the daemon.

`ExecutiveError` is the root. The command line's top-level handler (executive/cli.py) maps it:

- `InputError` — the user gave something that cannot be used (a typo, a missing file, an unknown
  scenario, a refused instruction): printed on stderr as one line that names what was wrong and what
  would be valid, exit 2.
- anything else, `InternalError` or an exception the code did not expect — a bug: a short
  "internal error, please report it" line (the traceback with `-v`), exit 1, so that a script never
  mistakes a bug for its own bad input.
"""

EXIT_OK, EXIT_INTERNAL, EXIT_INPUT, EXIT_HELP, EXIT_FAILED = 0, 1, 2, 3, 4


class ExecutiveError(Exception):
    """The root of the executive's own errors; `exit_code` is what the command line exits with."""

    exit_code = EXIT_INTERNAL


class InputError(ExecutiveError):
    """Bad input from the user: printed on stderr, exit code 2; says what was wrong and what is valid."""

    exit_code = EXIT_INPUT


class InternalError(ExecutiveError):
    """A state the code should never reach (a bug): exit code 1 with a request to report it."""

    exit_code = EXIT_INTERNAL
