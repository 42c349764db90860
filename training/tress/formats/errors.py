"""The one error every Tress reader and writer raises for a file it cannot handle."""
from __future__ import annotations

import os


class FormatError(ValueError):
    """A malformed file, or a hairstyle a format cannot hold.

    path:   the file, as given.
    offset: where the problem is: a byte offset for binary formats, a 1-based line number for
            text ones (`unit` says which), or None where no single place is to blame.
    reason: what is wrong, in words.
    """

    def __init__(self, path, offset: int | None, reason: str, unit: str = "byte") -> None:
        self.path = os.fspath(path)
        self.offset = None if offset is None else int(offset)
        self.reason = reason
        self.unit = unit
        where = "" if self.offset is None else f" {unit} {self.offset}:"
        super().__init__(f"{self.path}:{where} {reason}")

    def __reduce__(self):
        # Exceptions pickle through their args; ours has four, so say so (worker processes).
        return (type(self), (self.path, self.offset, self.reason, self.unit))
