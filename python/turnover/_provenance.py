"""Where an output file comes from: code version, git commit, creation time (architecture.md,
Contracts: every output file carries its resolved config, seed, code version and schema version).
"""

from __future__ import annotations

import datetime
import functools
import subprocess
from pathlib import Path

from turnover._core import __version__, build_commit


@functools.cache
def git_commit() -> str:
    """The commit of the source tree this package runs from: ``<40 hex digits>``, with
    ``-dirty`` appended when tracked files differ from it.

    An editable install asks git about its checkout now; an installed wheel reports the
    commit its extension was built from (`turnover._core.build_commit`, ``"unknown"`` when it
    was built outside a git checkout).
    """
    package = Path(__file__).resolve().parent
    root = package.parent.parent  # python/turnover -> repository root
    if not (root / "crates" / "turnover-core").is_dir():
        return build_commit
    try:
        head = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return build_commit
    if len(head) != 40:
        return build_commit
    return f"{head}-dirty" if dirty else head


def now() -> str:
    """The current time in UTC, ISO 8601 to the second."""
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


__all__ = ["__version__", "git_commit", "now"]
