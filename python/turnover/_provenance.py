"""Where an output file comes from: code version, git commit, creation time (architecture.md,
Contracts: every output file carries its resolved config, seed, code version and schema version).
"""

from __future__ import annotations

import datetime
import functools
import subprocess
from pathlib import Path

from turnover import _core
from turnover._core import __version__

#: The commit the extension was built from (an extension older than this attribute: unknown).
build_commit: str = getattr(_core, "build_commit", "unknown")


#: The paths whose changes change what runs; the same list as crates/turnover-py/build.rs.
CODE = ("crates", "python", "Cargo.toml", "Cargo.lock", "pyproject.toml")


@functools.cache
def git_commit() -> str:
    """The commit of the source tree this package runs from: ``<40 hex digits>``, with
    ``-dirty`` appended when tracked code differs from it (`CODE`: not the docs or data, so
    a sweep writing into a study directory of the checkout leaves the commit as it was).

    An editable install asks git about its checkout now (``"unknown"`` if git fails); an
    installed wheel reports the commit its extension was built from
    (`turnover._core.build_commit`, ``"unknown"`` when it was built outside a git checkout).
    """
    package = Path(__file__).resolve().parent
    root = package.parent.parent  # python/turnover -> repository root
    if not (root / "crates" / "turnover-core").is_dir():
        return build_commit
    git = ["git", "--no-optional-locks", "-C", str(root)]  # never rewrite the index
    try:
        head = subprocess.run(
            [*git, "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            [*git, "status", "--porcelain", "--untracked-files=no", "--", *CODE],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if len(head) != 40:
        return "unknown"
    return f"{head}-dirty" if dirty else head


def now() -> str:
    """The current time in UTC, ISO 8601 to the second."""
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


__all__ = ["__version__", "git_commit", "now"]
