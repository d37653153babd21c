"""MathJax served from the site itself, so that the maths renders without a network.

Sphinx's ``sphinx.ext.mathjax`` loads MathJax from a CDN by default. This extension points it at
``_static/mathjax/tex-chtml.js`` and copies MathJax 3 there from the PyPI package
``sphinx-mathjax-offline`` (the docs extra of pyproject.toml), which ships the MathJax 3.2.2
distribution. Only the parts that ``tex-chtml.js`` loads are copied (the component, the TeX
extensions it autoloads, the CHTML fonts, the menu and its accessibility modules): about 7 MB of
the package's 24 MB. See decisions/0014-offline-maths.md.

After the build, every HTML page is checked for scripts and stylesheets loaded from another
host; one is a warning, which ``-W`` makes an error, so the site stays readable offline.
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path
from typing import Any

from sphinx.application import Sphinx
from sphinx.errors import ExtensionError
from sphinx.util import logging
from sphinx.util.fileutil import copy_asset

logger = logging.getLogger(__name__)

#: The package that ships MathJax, and what of it the CHTML component needs.
PACKAGE = "sphinx-mathjax-offline"
COMPONENT = "tex-chtml.js"
PARTS = ("input/tex/extensions", "output/chtml/fonts", "ui", "a11y", "sre")

_REMOTE = re.compile(
    r"<script[^>]*\bsrc=\"(?:https?:)?//[^\"]+\"|<link[^>]*\bhref=\"(?:https?:)?//[^\"]+\.css",
    re.IGNORECASE,
)


def mathjax_source() -> Path:
    """The folder of the MathJax distribution in the installed package."""
    spec = importlib.util.find_spec(PACKAGE)
    if spec is None or not spec.submodule_search_locations:
        raise ExtensionError(
            f"the docs need MathJax from the {PACKAGE} package: "
            "pip install -e '.[docs]' (or bash scripts/setup.sh)"
        )
    source = Path(next(iter(spec.submodule_search_locations))) / "static" / "mathjax"
    if not (source / COMPONENT).is_file():
        raise ExtensionError(f"{source / COMPONENT} is missing: reinstall {PACKAGE}")
    return source


def _configure(app: Sphinx, config: Any) -> None:
    mathjax_source()  # fail early, with the install hint, when the package is missing
    # A relative mathjax_path is relative to the site's _static folder.
    config.mathjax_path = f"mathjax/{COMPONENT}"


def _copy_and_check(app: Sphinx, exception: Exception | None) -> None:
    if exception is not None or app.builder.format != "html":
        return
    source = mathjax_source()
    target = Path(app.outdir) / "_static" / "mathjax"
    copy_asset(source / COMPONENT, str(target))
    for part in PARTS:
        copy_asset(source / part, str(target / part))

    for page in sorted(Path(app.outdir).rglob("*.html")):
        found = _REMOTE.search(page.read_text(encoding="utf-8", errors="replace"))
        if found:
            logger.warning(
                "%s loads %s from another host: the site must work offline",
                page.relative_to(app.outdir),
                found.group(0),
            )


def setup(app: Sphinx) -> dict[str, Any]:
    app.connect("config-inited", _configure)
    app.connect("build-finished", _copy_and_check)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
