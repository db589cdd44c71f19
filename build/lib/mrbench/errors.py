"""The errors every layer may raise: a leaf module that imports nothing of mrbench."""

from __future__ import annotations


class ConfigError(ValueError):
    """A value that cannot be used; the message is one line naming the key (or argument)
    and the allowed values. The CLI prints it and exits 2."""
