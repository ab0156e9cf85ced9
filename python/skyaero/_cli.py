"""The ``skyaero`` command a pip install puts on the PATH: the same command line as the Rust
binary, from the native module."""

from __future__ import annotations

import sys
from typing import List, Optional

from . import _native


def main(argv: Optional[List[str]] = None) -> int:
    """Run the command line (``argv`` without the program name; default ``sys.argv[1:]``)."""
    args = sys.argv[1:] if argv is None else argv
    sys.stdout.flush()
    sys.stderr.flush()
    return int(_native.main(["skyaero", *args]))


def _entry() -> None:
    sys.exit(main())
