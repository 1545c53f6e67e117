"""The error every bad input raises, from a malformed file to a NaN in a dict."""


class InputError(ValueError):
    """Bad input: names the file, the field and the reason, as the command line does.

    ``str(error)`` is the command line's message word for word:
    ``"<file>: field '<field>': <reason>"``.
    """

    def __init__(self, file: str, field: str, reason: str) -> None:
        self.file = file
        self.field = field
        self.reason = reason
        message = file if file else "<input>"
        if field:
            message += f": field '{field}'"
        message += f": {reason}"
        super().__init__(message)

    def __reduce__(self):  # picklable, so a Dask worker can hand it back
        return (InputError, (self.file, self.field, self.reason))
