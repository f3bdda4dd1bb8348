"""Run the notebooks as tests when nbmake is installed (the ``test`` extra has it).

``python -m pytest`` collects ``docs/notebooks`` (a ``testpaths`` entry): every notebook
runs top to bottom and fails on an error, without ``--nbmake`` on the command line, and
plain pytest works where nbmake is not installed (then no notebook is collected).

A documentation build executes every notebook too, and fails on any error. When a test
run checks a site built just before (``MOTIONCONE_DOCS_HTML`` names it, as in
``.ci/run``), the notebooks are not run a second time: ``tests/test_docs.py`` checks
that their pages carry the outputs and no traceback.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

try:
    from nbmake.pytest_items import NotebookFile
except ImportError:  # pragma: no cover - without the test extra
    NotebookFile = None


def pytest_collect_file(file_path: Path, parent: Any) -> Any:
    """Each notebook here is one test (unless ``--nbmake`` already collects it)."""
    if (NotebookFile is None or file_path.suffix != ".ipynb"
            or parent.config.option.nbmake or os.environ.get("MOTIONCONE_DOCS_HTML")):
        return None
    return NotebookFile.from_parent(parent, path=file_path)
