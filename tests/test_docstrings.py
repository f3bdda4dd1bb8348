"""Every public function and class documents every parameter (numpydoc), with an example
where it is a main entry point (in the style of python-control's docstrings_test)."""

import inspect
import re

import pytest

import motioncone
import motioncone.plot
import motioncone.robust
import motioncone.sim
import motioncone.symbolic

MODULES = [motioncone, motioncone.sim, motioncone.plot, motioncone.symbolic, motioncone.robust]
PUBLIC = sorted(
    {(m.__name__, name): getattr(m, name) for m in MODULES for name in m.__all__
     if callable(getattr(m, name)) and not inspect.ismodule(getattr(m, name))}.items()
)
ENTRY_POINTS = {"compute_curvature_bounds", "compute_robust_curvature_bounds", "slide_after_arc",
                "simulate_push", "derive_curvature_bounds", "paper_curvature_bounds"}


def documented_parameters(doc: str) -> set[str]:
    m = re.search(r"\n\s*Parameters\n\s*-+\n(.*?)(\n\s*\n\s*[A-Z][a-z]+\n\s*-+\n|\Z)", doc, re.S)
    if not m:
        return set()
    names = set()
    lines = m.group(1).splitlines()
    indent = min(len(ln) - len(ln.lstrip()) for ln in lines if ln.strip())
    for ln in lines:
        if ln.strip() and len(ln) - len(ln.lstrip()) == indent:
            head = ln.split(" : ")[0].strip()
            names.update(n.strip().lstrip("*") for n in head.split(","))
    return names


@pytest.mark.parametrize("key, obj", PUBLIC, ids=lambda v: v if isinstance(v, str) else "")
def test_parameters_are_documented(key, obj):
    doc = inspect.getdoc(obj)
    assert doc and len(doc.splitlines()[0]) > 10, f"{key} has no summary line"
    target = obj.__init__ if inspect.isclass(obj) and "Parameters" not in doc else obj
    try:
        sig = inspect.signature(target)
    except (TypeError, ValueError) as err:  # nothing to check the docstring against
        pytest.fail(f"{key}: no signature to check its Parameters against ({err})")
    params = [p for p in sig.parameters.values()  # (*args, **kwargs: nothing to document)
              if p.name not in ("self", "cls") and p.kind not in (p.VAR_POSITIONAL,
                                                                   p.VAR_KEYWORD)]
    if not params:
        return
    if inspect.isclass(obj) and "Parameters" not in doc:
        pytest.fail(f"class {key} lacks a Parameters section")
    documented = documented_parameters(doc)
    missing = [p.name for p in params if p.name not in documented]
    assert not missing, f"{key}: undocumented parameters {missing}"


@pytest.mark.parametrize("name", sorted(ENTRY_POINTS))
def test_entry_points_have_examples(name):
    found = [o for (m, n), o in PUBLIC if n == name]
    assert found, f"entry point {name} is not in any checked module's __all__"
    obj = found[0]
    assert "Examples\n--------" in inspect.getdoc(obj)
