"""The project's error for a bad input a user can fix: the command line prints its message, exit 2."""


class UsageError(ValueError):
    """A bad argument of a job (the command line prints the message, no traceback)."""
