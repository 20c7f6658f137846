"""The project's one input-error type.

Every validation failure anywhere in the project (scenario files, dataclass constructors, command
flags) raises `InputError` with a one-line message that starts with the key path or flag at fault and
says what is allowed. The CLI turns it into exit status 2 without a traceback.
"""


class InputError(ValueError):
    """Invalid user input: the message names the key or flag and what is allowed."""
