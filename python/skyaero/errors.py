"""The exceptions skyaero raises, by class of problem, as the command line's exit status.

- :class:`SkyaeroError`: every error of skyaero;

  - :class:`InputError`: an input that cannot be used (the CLI's exit 2):
    :class:`ReadError` (a workbook or deck file that cannot be read: a missing file, a label
    not found, a cell that holds text where a number belongs), :class:`DeckError` (values that
    do not make a deck: a table that is empty, a weight of 0) and :class:`UncertaintyError`
    (an uncertainty model that cannot vary the deck);
  - :class:`FlightError`: a usable deck whose flight fails physically (the CLI's exit 1);
  - :class:`OutputError`: an output refused (an input, or a file that is not a skyaero result)
    or not written.

The message is the command line's: it names the file, the sheet and cell, the label, what was
found and what was expected. ``sheet`` and ``cell`` hold the first cell it names
(``Input`` and ``C30`` for ``Input!C30``), or None.
"""

from __future__ import annotations

import re
from typing import Optional

_CELL = re.compile(r"(?:'([^']+)'|([A-Za-z_][\w .-]*?))!\$?([A-Z]{1,3})\$?([0-9]+)")

__all__ = [
    "SkyaeroError",
    "InputError",
    "ReadError",
    "DeckError",
    "UncertaintyError",
    "FlightError",
    "OutputError",
]


class SkyaeroError(Exception):
    """Every error of skyaero: the message says what, where and what to do."""

    sheet: Optional[str]
    cell: Optional[str]

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message
        self.sheet, self.cell = _first_cell(message)


def _first_cell(message: str) -> "tuple[Optional[str], Optional[str]]":
    m = _CELL.search(message)
    if m is None:
        return None, None
    sheet = (m.group(1) or m.group(2)).strip()
    sheet = sheet.split(" ")[-1] if m.group(2) else sheet
    return sheet, m.group(3) + m.group(4)


class InputError(SkyaeroError):
    """An input that cannot be used: nothing was flown."""


class ReadError(InputError):
    """A workbook or deck file that cannot be read, or an input in it that cannot be used."""


class DeckError(InputError):
    """Values that do not make a deck: each problem names its cell or deck field."""


class UncertaintyError(InputError):
    """An uncertainty model that cannot vary the deck."""


class FlightError(SkyaeroError):
    """A usable deck whose flight fails physically (never leaves the launcher, no impact)."""


class OutputError(SkyaeroError):
    """An output refused or not written; nothing was replaced."""
