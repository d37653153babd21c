"""Links from the Markdown pages to files outside docs/.

The pages link to source files with relative paths (``../crates/turnover-core/src/params.rs``)
so that they work when read in the repository. In the site such a link would be a missing
reference (or a download of a source file); this transform makes it a link to the file in the
repository named by the Cargo workspace (``[workspace.package] repository``), with a warning
when the file does not exist. A link to a file outside the repository keeps its text and
loses the link, since the site cannot point to it.
"""

from __future__ import annotations

import posixpath
import re
from pathlib import Path
from typing import Any

from docutils import nodes
from sphinx import addnodes
from sphinx.application import Sphinx
from sphinx.transforms import SphinxTransform
from sphinx.util import logging

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

_SCHEME = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")
logger = logging.getLogger(__name__)


def repository_url(root: Path) -> str:
    """The repository URL of the Cargo workspace, without a trailing slash."""
    with open(root / "Cargo.toml", "rb") as f:
        workspace = tomllib.load(f)
    return workspace["workspace"]["package"]["repository"].rstrip("/")


class RepositoryLinks(SphinxTransform):
    """Rewrite MyST links whose target lies outside the documentation's source folder."""

    default_priority = 100

    def apply(self, **kwargs: Any) -> None:
        srcdir = Path(self.env.srcdir).resolve()
        root = srcdir.parent
        url = repository_url(root)
        here = Path(self.env.doc2path(self.env.docname)).resolve().parent
        for node in list(self.document.findall(addnodes.pending_xref)) + list(
            self.document.findall(addnodes.download_reference)
        ):
            if node.get("reftype") != "myst":
                continue
            target = str(node.get("reftarget", ""))
            if not target or _SCHEME.match(target) or target.startswith("#"):
                continue
            path_part, _, anchor = target.partition("#")
            resolved = (here / path_part).resolve()
            if resolved == srcdir or srcdir in resolved.parents:
                continue
            text = node.astext()
            if resolved == root or root in resolved.parents:
                if not resolved.exists():
                    logger.warning(
                        "link to %s, which is not in the repository",
                        path_part,
                        location=node,
                        type="repository_links",
                        subtype="missing",
                    )
                relative = resolved.relative_to(root).as_posix()
                kind = "tree" if path_part.endswith("/") or resolved.is_dir() else "blob"
                refuri = posixpath.join(url, kind, "main", relative)
                if anchor:
                    refuri += "#" + anchor
                new: nodes.Node = nodes.reference(text, "", refuri=refuri)
                new.extend(_plain_children(node))
            else:
                new = nodes.inline(text, "")
                new.extend(_plain_children(node))
            node.replace_self(new)


def _plain_children(node: nodes.Element) -> list[nodes.Node]:
    """The link's content (text, literal) without MyST's xref wrapper classes."""
    children = []
    for child in node.children:
        child = child.deepcopy()
        if isinstance(child, nodes.Element):
            child["classes"] = [c for c in child["classes"] if c not in ("xref", "myst")]
        children.append(child)
    return children


def setup(app: Sphinx) -> dict[str, Any]:
    app.add_transform(RepositoryLinks)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
