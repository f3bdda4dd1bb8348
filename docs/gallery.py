"""Build the gallery: run every script in examples/ and publish its code and output.

Run by mkdocs-gen-files during `mkdocs build`; a failing example fails the build.
"""

from __future__ import annotations

import ast
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import mkdocs_gen_files

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))
FIGURE_FLAG = {"sensitivity_experiment.py": "--plot", "pictures.py": "--out"}

index = ["# Gallery", "", "Every script in `examples/`, run while these pages were built "
         "(the test suite runs them too).", ""]
for script in EXAMPLES:
    name = script.stem
    doc = ast.get_docstring(ast.parse(script.read_text())) or name
    title = doc.splitlines()[0]
    index.append(f"- [{title}]({name}.md)")
    with tempfile.TemporaryDirectory() as tmp:
        args = [sys.executable, str(script)]
        flag = FIGURE_FLAG.get(script.name)
        if flag:
            args += [flag, str(Path(tmp) / f"{name}.png") if flag == "--plot" else tmp]
        env = {**os.environ, "MPLBACKEND": "Agg"}
        res = subprocess.run(args, capture_output=True, text=True, cwd=tmp, env=env, timeout=900)
        if res.returncode != 0:
            raise RuntimeError(f"example {script.name} failed:\n{res.stderr}")
        figures = sorted(Path(tmp).glob("*.png"))
        page = [f"# {title}", "", "\n".join(doc.splitlines()[1:]).strip(), "",
                f"```python\n{script.read_text()}```", "", "Output:", "",
                f"```text\n{res.stdout}```", ""]
        for fig in figures:
            target = f"gallery/{fig.name}"
            with mkdocs_gen_files.open(target, "wb") as fh:
                fh.write(fig.read_bytes())
            page += [f"![{fig.stem}]({fig.name})", ""]
    with mkdocs_gen_files.open(f"gallery/{name}.md", "w") as fh:
        fh.write("\n".join(page))
with mkdocs_gen_files.open("gallery/index.md", "w") as fh:
    fh.write("\n".join(index) + "\n")
