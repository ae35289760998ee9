"""The one error type the command line turns into a one-line message and exit code 2."""


class PlaygroundError(Exception):
    """Bad input or a missing system piece, explained in one line.

    The message names the file, line or key at fault and what is allowed; the
    CLI prints it as ``playground: <message>`` and exits with code 2.
    """

    exit_code = 2

    def __str__(self) -> str:
        # Multi-line driver logs are folded so that the message stays one line.
        return " ".join(str(self.args[0]).split()) if self.args else ""

    def _render_traceback_(self) -> list[str]:
        """IPython's hook (a notebook, the IPython shell): the one line as the cell's whole traceback."""
        return [f"{type(self).__name__}: {self}"]
