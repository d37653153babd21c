"""The version comes from one place and the files that restate it agree.

The Cargo workspace's version is compiled into the engine (`turnover._core.__version__`) and
read by maturin for the wheel; `CITATION.cff` and `CHANGELOG.md` restate it by hand, so they
are checked here. The licence is the workspace's, BSD-3-Clause.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

from click.testing import CliRunner

import turnover
from turnover.cli import main

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parent.parent


def workspace() -> dict:
    with open(ROOT / "Cargo.toml", "rb") as f:
        return tomllib.load(f)["workspace"]["package"]


def test_the_package_has_the_cargo_workspace_version():
    assert turnover.__version__ == workspace()["version"]


def test_the_command_line_reports_the_version():
    result = CliRunner().invoke(main, ["--version"])
    assert result.exit_code == 0
    assert result.output.strip() == f"turnover, version {turnover.__version__}"


def test_citation_and_changelog_name_the_version():
    citation = (ROOT / "CITATION.cff").read_text(encoding="utf-8")
    assert re.search(r"^version: (\S+)$", citation, re.M)[1] == turnover.__version__
    assert "arXiv:2512.01995" in citation
    changelog = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    newest = re.search(r"^## \[([^\]]+)\]", changelog, re.M)[1]
    assert newest == turnover.__version__


def test_one_licence():
    assert workspace()["license"] == "BSD-3-Clause"
    with open(ROOT / "pyproject.toml", "rb") as f:
        project = tomllib.load(f)["project"]
    declared = project["license"]
    assert (declared if isinstance(declared, str) else declared["text"]) == "BSD-3-Clause"
    text = (ROOT / "LICENSE").read_text(encoding="utf-8")
    assert text.startswith("BSD 3-Clause License")
    assert "license: BSD-3-Clause" in (ROOT / "CITATION.cff").read_text(encoding="utf-8")


def test_the_extension_names_the_commit_it_was_built_from(monkeypatch, tmp_path):
    from turnover import _provenance

    built = turnover._core.build_commit
    assert re.fullmatch(r"[0-9a-f]{40}(-dirty)?|unknown", built), built
    # a package outside a turnover checkout (an installed wheel) reports the build's commit
    fake = tmp_path / "site-packages" / "turnover" / "_provenance.py"
    fake.parent.mkdir(parents=True)
    fake.touch()
    monkeypatch.setattr(_provenance, "__file__", str(fake))
    _provenance.git_commit.cache_clear()
    try:
        assert _provenance.git_commit() == built
    finally:
        _provenance.git_commit.cache_clear()


def test_the_wheel_script_builds_for_old_glibc():
    """scripts/wheel.sh (too slow for every CI run: a release build from scratch) builds the
    manylinux2014 wheel with zig and checks its tag; the installation page shows that command,
    not the plain `maturin build`, whose wheel needs the building machine's glibc."""
    script = (ROOT / "scripts" / "wheel.sh").read_text(encoding="utf-8")
    assert "--zig" in script
    assert "--compatibility manylinux2014" in script
    assert "auditwheel" in script
    assert 'bin/turnover" --version' in script  # the installed wheel's command
    page = (ROOT / "docs" / "getting-started.md").read_text(encoding="utf-8")
    assert "bash scripts/wheel.sh" in page
    assert "maturin build --release  " not in page
