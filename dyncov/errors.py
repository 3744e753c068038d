"""The errors dyncov raises for bad input, and the neutral base that sonarsim's share.

``InputError`` is the one class a caller (the ``sonarsim`` command line, a notebook) catches to
handle every bad-input error of both packages; neither package's error is a kind of the other's.
"""


class InputError(ValueError):
    """Bad input: a value out of range, of the wrong shape or type, not finite, or a file that
    is not what it should be. The message names what is wrong and what would be valid."""


class DyncovInputError(InputError):
    """An input to dyncov is out of range, of the wrong shape or not finite."""
