"""Reading the files users hand to turnover (configs, study files) and those it writes
(index.json, status.json)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any


def read_text(path: Path, error: type[Exception], what: str) -> str:
    """The UTF-8 text of `path`; a missing or unreadable file raises `error` naming the path
    and `what` it should have been (e.g. "config file")."""
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{path}: {what} not found") from None
    except (OSError, UnicodeDecodeError) as e:
        raise error(f"{path}: cannot read the {what} ({e})") from None


def read_json_document(
    path: Path, error: type[Exception], fmt: str, what: str
) -> dict[str, Any] | None:
    """The JSON object in `path` whose "format" is `fmt`, or None if there is no file. An
    unreadable file, invalid JSON or another format raises `error`; the last says that the
    directory holding `path` is not `what` (e.g. "turnover run directory")."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return None
    except OSError as e:
        raise error(f"{path}: cannot be read ({e.strerror})") from None
    except UnicodeDecodeError as e:
        raise error(f"{path}: cannot be read ({e})") from None
    try:
        document = json.loads(text)
    except json.JSONDecodeError as e:
        raise error(f"{path}: not valid JSON ({e})") from None
    if not isinstance(document, dict) or document.get("format") != fmt:
        raise error(f"{path.parent}: not a {what} ({path.name} is not ours)")
    return document
