"""The one exception type of the Python side: raised deep, caught once (operator or CLI)."""


class FapmuscleError(Exception):
    """Bad input or a failed step, with a message that names the file/element and what to do."""
