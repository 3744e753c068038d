"""The ``sonarsim`` command's entry point, apart from the package it starts.

Importing sonarsim loads NumPy, Numba and SciPy (a second or more). A Ctrl-C in that time used
to print a 30-line traceback, because the command's own handler is only set up once the import
is done. This module imports nothing heavy, so it can catch that interrupt and say so in one
line, with the same exit status (130) as an interrupt later on. A Ctrl-C that lands while a
compiled extension module initialises (SciPy's) surfaces as an ImportError caused by the
KeyboardInterrupt: that is the same interrupt.
"""

import sys

INTERRUPTED = "sonarsim: interrupted while starting (nothing was run or written)"


def _caused_by_interrupt(error):
    while error is not None:
        if isinstance(error, KeyboardInterrupt):
            return True
        error = error.__cause__ or error.__context__
    return False


def main(argv=None):
    """Import the command line and run it; exit status 130 on a Ctrl-C while starting."""
    try:
        from sonarsim.cli import main as cli_main
    except KeyboardInterrupt:
        print(INTERRUPTED, file=sys.stderr)
        return 130
    except ImportError as error:
        if not _caused_by_interrupt(error):
            raise
        print(INTERRUPTED, file=sys.stderr)
        return 130
    return cli_main(argv)
