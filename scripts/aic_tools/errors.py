"""The error that stops a sweep before any run starts."""


class SweepError(Exception):
    """An error that stops the sweep before any run starts; the message says what and where."""
