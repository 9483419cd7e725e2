"""What every subcommand shares: error reporting and exit codes.

Holds: the exit codes and the one place that turns a user's mistake into one line
on stderr.
"""

from __future__ import annotations

__all__ = ["EXIT_OK", "EXIT_FAILED", "EXIT_USAGE", "EXIT_INTERRUPTED"]

#: The command did its job.
EXIT_OK = 0
#: The command ran but what it checks did not hold (for example an unexplained printed number).
EXIT_FAILED = 1
#: A user error: a bad flag value, an unreadable model file, an output path that cannot be written.
EXIT_USAGE = 2
#: Interrupted with Ctrl-C.
EXIT_INTERRUPTED = 130
