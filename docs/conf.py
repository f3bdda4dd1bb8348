"""Sphinx configuration of the motioncone documentation.

Build: ``pip install ".[docs]" && sphinx-build -W -n -b html docs build/docs``
(``-W``: every warning is an error; ``-n``: every cross-reference must resolve).
The build runs every script of ``examples/`` (the gallery) and executes every
notebook; any failure fails the build. Mathematics is rendered by a MathJax bundled
with the ``sphinx-mathjax-offline`` package: the site needs no network.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

import motioncone  # noqa: E402

project = "motioncone"
author = "motioncone developers"
copyright = "motioncone developers"  # noqa: A001
release = version = motioncone.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax 3 copied into _static: formulas render offline
    "numpydoc",
    "myst_nb",
    "matplotlib.sphinxext.plot_directive",
    "motioncone_docs",  # the gallery, the top-level aliases, dataclass attributes
]

exclude_patterns = ["_build", "**.ipynb_checkpoints", "conftest.py"]
nitpicky = True
# Objects of other libraries are named in text, not linked: the build has no network
# for their inventories.
nitpick_ignore_regex = [
    (r"py:.*", r"(numpy|scipy|matplotlib|mpl_toolkits|sympy|argparse|collections|enum)(\..*)?"),
    (r"py:.*", r"(typing\.)?(Any|Callable|Sequence|Literal|Protocol|NamedTuple)"),
]

# -- autodoc and numpydoc ---------------------------------------------------------------
autodoc_typehints = "none"  # the numpydoc sections give the types and shapes
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "show-inheritance": False}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set[str] = set()

# -- MyST and the notebooks ---------------------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
myst_heading_anchors = 3
nb_execution_mode = "force"  # every notebook runs at every build
nb_execution_raise_on_error = True
nb_execution_timeout = 600
nb_execution_show_tb = True

# -- pictures -------------------------------------------------------------------------------
plot_include_source = False
plot_html_show_source_link = False
plot_html_show_formats = False
plot_formats = [("png", 110)]

# -- HTML -------------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"motioncone {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
}
html_show_sourcelink = False
html_static_path: list[str] = []
