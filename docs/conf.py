"""Sphinx configuration of the turnover documentation site.

Build it with ``bash scripts/docs.sh`` (which installs the docs extra into .venv when missing)
or, in a set-up .venv, ``.venv/bin/sphinx-build -W --keep-going -b html docs docs/_build/html``.
The pages are Markdown (MyST); the tutorial page is the notebook docs/tutorial.ipynb (also
reached as examples/tutorial.ipynb, a link), executed by MyST-NB at every build; the API
reference is generated from the package's docstrings, so the package and its engine must be
importable (``bash scripts/setup.sh``). Neither the build nor the built site needs a network:
MathJax is served from the site (docs/_ext/offline_mathjax.py; decisions 0009 and 0014).
"""

from __future__ import annotations

import sys
from pathlib import Path

import turnover

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))

project = "turnover"
author = "The turnover developers"
copyright = "The turnover developers"
# One version: the Cargo workspace's, compiled into turnover._core by maturin.
release = turnover.__version__
version = ".".join(release.split(".")[:2])

extensions = [
    "myst_nb",  # MyST Markdown pages and Jupyter notebooks (includes myst_parser)
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "offline_mathjax",
    "repository_links",
]

root_doc = "index"
exclude_patterns = ["_build", "_ext", "Thumbs.db", ".DS_Store", "**/tutorial-output"]

# The tutorial notebook is stored without outputs and executed at every build (about 15 s, a
# quick-scale run), in a temporary folder, so the page shows what this version computes. An
# error in a cell fails the build.
nb_execution_mode = "auto"
nb_execution_in_temp = True
nb_execution_timeout = 120
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_merge_streams = True

# MyST: $...$ and $$...$$ math as written in the Markdown pages, ::: fences, anchors for the
# headings that pages link to (model.md#units).
myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
# Anchors as GitHub makes them, so that a link such as output.md#observablesnc works in both.
myst_heading_slug_func = "mdit_py_plugins.anchors.index.slugify"

# Docstrings: `Name` in single backticks is a cross-reference where it resolves, plain code where
# it does not (no warning: docstrings also quote config keys and engine names that way).
default_role = "py:obj"
autodoc_default_options = {"members": True, "member-order": "bysource"}
autodoc_typehints = "signature"
autodoc_typehints_format = "short"
autodoc_preserve_defaults = True
napoleon_google_docstring = True
napoleon_numpy_docstring = True
napoleon_use_rtype = False

# No intersphinx: the build must work offline. Links to numpy or xarray are written as URLs.

# Furo: the theme of many scientific Python projects, with a search box and a light/dark mode;
# it loads nothing from other hosts.
html_theme = "furo"
html_title = f"turnover {release}"
html_static_path: list[str] = []
html_show_sourcelink = True


def _skip_namedtuple_fields(app, what, name, obj, skip, options):
    """A NamedTuple's fields are documented by its docstring's Attributes section; autodoc's
    own entries for them ("Alias for field number 0") would describe them a second time."""
    doc = getattr(obj, "__doc__", None) or ""
    if what == "class" and doc.startswith("Alias for field number"):
        return True
    return None


def setup(app):
    app.connect("autodoc-skip-member", _skip_namedtuple_fields)
