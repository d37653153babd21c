"""Reading the text files users hand to turnover (configs, study files)."""

from __future__ import annotations

from pathlib import Path


def read_text(path: Path, error: type[Exception], what: str) -> str:
    """The UTF-8 text of `path`; a missing or unreadable file raises `error` naming the path
    and `what` it should have been (e.g. "config file")."""
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{path}: {what} not found") from None
    except (OSError, UnicodeDecodeError) as e:
        raise error(f"{path}: cannot read the {what} ({e})") from None
