"""The tutorial notebook (examples/tutorial.ipynb) runs from start to end, so it never rots.

It is executed by nbclient in a Jupyter kernel of this interpreter (the venv's python, where
turnover is installed), in a temporary folder that receives its outputs. Skipped when the
notebook tools (nbclient, nbformat, ipykernel: the test extra) are not installed.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import pytest

NOTEBOOK = Path(__file__).resolve().parent.parent / "examples" / "tutorial.ipynb"
#: The tutorial is meant to run at quick scale; it takes about 10 s on the development machine.
TIME_LIMIT = 60.0

for module in ("nbclient", "nbformat", "ipykernel", "jupyter_client"):
    pytest.importorskip(
        module,
        reason=f"{module} is missing: the tutorial test needs nbclient, nbformat and ipykernel "
        "(pip install -e '.[test]', or bash scripts/setup.sh)",
    )

import nbformat  # noqa: E402
from jupyter_client.kernelspec import KernelSpec, KernelSpecManager  # noqa: E402
from jupyter_client.manager import AsyncKernelManager  # noqa: E402
from nbclient import NotebookClient  # noqa: E402
from traitlets import default  # noqa: E402


class _ThisInterpreter(KernelSpecManager):
    """Every kernel name starts an ipykernel of the interpreter running the tests, whatever
    kernels the user has installed."""

    def get_kernel_spec(self, kernel_name: str) -> KernelSpec:
        return KernelSpec(
            argv=[sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
            display_name=f"Python ({sys.executable})",
            language="python",
            name=kernel_name,
        )


class _Kernel(AsyncKernelManager):
    """The kernel manager nbclient creates (and shuts down) for the notebook."""

    @default("kernel_spec_manager")
    def _kernel_spec_manager_default(self) -> KernelSpecManager:
        return _ThisInterpreter()


def test_tutorial_runs(tmp_path):
    nb = nbformat.read(NOTEBOOK, as_version=4)
    client = NotebookClient(
        nb,
        kernel_manager_class=_Kernel,
        timeout=120,
        allow_errors=False,
        resources={"metadata": {"path": str(tmp_path)}},
    )
    began = time.perf_counter()
    client.execute()
    elapsed = time.perf_counter() - began

    outputs = [output for cell in nb.cells if cell.cell_type == "code" for output in cell.outputs]
    stderr = "".join(o.get("text", "") for o in outputs if o.get("name") == "stderr")
    assert "Warning" not in stderr, f"the tutorial printed a warning:\n{stderr}"
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) == 2, "the tutorial shows the fractions and the snapshot"
    for name in ("config.toml", "observables.nc", "trajectory.gsd", "checkpoint.ckpt"):
        assert (tmp_path / "tutorial-output" / "h-vs-l" / name).is_file()
    assert elapsed < TIME_LIMIT, f"the tutorial took {elapsed:.0f} s; keep it at quick scale"
