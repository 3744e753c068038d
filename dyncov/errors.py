"""The error dyncov raises for bad input."""


class DyncovInputError(ValueError):
    """An input to dyncov is out of range, of the wrong shape or not finite."""
