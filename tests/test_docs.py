"""The documentation site builds, and what it shows a reader is rendered.

The site is built once per session with ``sphinx-build -W -n`` (every warning an error,
every cross-reference resolved), or taken from ``MOTIONCONE_DOCS_HTML`` when a build was
just made (``.ci/run`` builds it once, before the test suite). The checks read the HTML
as a browser shows it: no reST or MyST role or directive in the visible text, no raw TeX
outside the elements MathJax typesets, MathJax served from the site itself (no network),
every image and every internal link present, every public name, constant and dataclass
field of the API documented, every notebook page carrying its outputs.
"""

from __future__ import annotations

import dataclasses
import html.parser
import importlib
import os
import re
import subprocess
import sys
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
DOCS_EXTRA = ("sphinx", "numpydoc", "myst_nb", "pydata_sphinx_theme", "matplotlib", "sympy")


@pytest.fixture(scope="session")
def site(tmp_path_factory):
    built = os.environ.get("MOTIONCONE_DOCS_HTML")
    if built:
        path = Path(built)
        assert (path / "index.html").is_file(), f"MOTIONCONE_DOCS_HTML={built} holds no site"
        return path
    for name in DOCS_EXTRA + ("sphinx-mathjax-offline",):
        if importlib.util.find_spec(name) is None:
            pytest.skip(f"building the docs needs the docs extra: pip install \".[docs]\" "
                        f"({name} is missing)")
    out = tmp_path_factory.mktemp("docs") / "html"
    res = subprocess.run([sys.executable, "-m", "sphinx", "-W", "-n", "--keep-going", "-q",
                          "-b", "html", str(DOCS), str(out)], capture_output=True, text=True,
                         timeout=1200, check=False)
    warnings = [ln for ln in res.stderr.splitlines() if "IPKernelApp" not in ln]
    assert res.returncode == 0, "\n".join(warnings[-60:])
    return out


class _Page(html.parser.HTMLParser):
    """Visible text outside and inside math, images, links and element ids of a page."""

    SKIP = {"script", "style", "pre", "code", "textarea", "svg"}

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.text: list[str] = []  # visible prose, outside code and math
        self.images: list[str] = []
        self.links: list[str] = []
        self.scripts: list[str] = []
        self.ids: set[str] = set()
        self._stack: list[tuple[str, bool, bool]] = []  # (tag, in skip, in math)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        skip, math = self._stack[-1][1:] if self._stack else (False, False)
        classes = (a.get("class") or "").split()
        skip = skip or tag in self.SKIP or "highlight" in classes
        math = math or "math" in classes
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "img":
            self.images.append(a.get("src") or "")
        if tag == "a" and a.get("href"):
            self.links.append(a["href"])
        if tag in ("script", "link") and (a.get("src") or a.get("href")):
            self.scripts.append(a.get("src") or a.get("href") or "")
        if tag not in ("img", "br", "hr", "meta", "link", "input", "source"):
            self._stack.append((tag, skip, math))

    def handle_endtag(self, tag):
        for i in range(len(self._stack) - 1, -1, -1):
            if self._stack[i][0] == tag:
                del self._stack[i:]
                break

    def handle_data(self, data):
        skip, math = self._stack[-1][1:] if self._stack else (False, False)
        if not skip and not math:
            self.text.append(data)


def _pages(site):
    return {p: p.read_text() for p in sorted(site.rglob("*.html"))
            if "_static" not in p.parts and "_sources" not in p.parts}


@pytest.fixture(scope="session")
def parsed(site):
    out = {}
    for path, source in _pages(site).items():
        page = _Page()
        page.feed(source)
        out[path] = page
    return out


LITERAL_MARKUP = re.compile(
    r":(func|class|data|attr|meth|mod|obj|exc|math|ref|doc|term|py:\w+):`"  # reST roles
    r"|\{(func|class|data|attr|meth|mod|obj|math|ref|doc)\}`"  # MyST roles
    r"|^\s*\.\. [a-z][\w-]*::|```\{|:::\{"  # directives
    r"|^\s*(Parameters|Returns|Raises|Attributes)\n\s*-{5,}",  # a numpydoc section as text
    flags=re.M,
)
RAW_TEX = re.compile(r"\$\$|\$\\|\\\(|\\\[|\\(frac|displaystyle|begin\{|sqrt|theta|mu|tau|"
                     r"omega|gamma|le|ge|cdot|operatorname|mathsf)\b")


def test_the_site_has_every_page(site):
    for page in ("index", "theory", "conventions", "api/index", "api/bounds", "api/plot",
                 "api/symbolic", "changelog", "_generated/gallery/index",
                 "notebooks/02_symbolic_derivation"):
        assert (site / f"{page}.html").is_file(), page


def test_no_role_or_directive_is_shown_literally(parsed):
    bad = {}
    for path, page in parsed.items():
        hits = LITERAL_MARKUP.findall("".join(page.text))
        if hits:
            bad[path.name] = hits[:5]
    assert not bad


def test_no_raw_tex_outside_math(parsed):
    bad = {}
    for path, page in parsed.items():
        hits = [m.group(0) for m in RAW_TEX.finditer("".join(page.text))]
        if hits:
            bad[str(path)] = hits[:5]
    assert not bad


def test_mathjax_is_served_by_the_site(site, parsed):
    for path, page in parsed.items():
        remote = [s for s in page.scripts if urlparse(s).scheme in ("http", "https")]
        assert not remote, (path, remote)
    theory = parsed[site / "theory.html"]
    (mathjax,) = [s for s in theory.scripts if "mathjax" in s]
    assert (site / urlparse(mathjax).path).is_file()
    assert (site / "_static/mathjax/output/chtml/fonts/woff-v2/MathJax_Main-Regular.woff").is_file()


def test_theory_is_mathematics_with_the_construction_figure(site, parsed):
    source = (site / "theory.html").read_text()
    assert source.count('class="math notranslate nohighlight"') >= 20
    assert any(Path(unquote(img)).name.startswith("theory") for img in
               parsed[site / "theory.html"].images)


def test_every_image_and_internal_link_is_there(site, parsed):
    ids = {path: page.ids for path, page in parsed.items()}
    missing = []
    for path, page in parsed.items():
        for src in page.images:
            if urlparse(src).scheme in ("", "file") and not src.startswith("data:"):
                if not (path.parent / unquote(urlparse(src).path)).is_file():
                    missing.append((path.name, src))
        for href in page.links:
            url = urlparse(href)
            if url.scheme or href.startswith(("mailto:", "#")) or not url.path:
                continue
            target = (path.parent / unquote(url.path)).resolve()
            if not target.is_file():
                missing.append((path.name, href))
            elif url.fragment and target.suffix == ".html" and target in ids \
                    and url.fragment not in ids[target]:
                missing.append((path.name, href))
    assert not missing


def _documented(parsed):
    return set().union(*(p.ids for path, p in parsed.items() if "api" in path.parts))


def _lookup(name):
    module, _, attr = name.rpartition(".")
    obj = importlib.import_module(module)
    return getattr(obj, attr)


def test_every_public_name_constant_and_field_is_documented(parsed):
    sys.path.insert(0, str(DOCS / "_ext"))
    from motioncone_docs import _is_type_alias, api_modules
    documented = _documented(parsed)
    ids = {i for i in documented if i.startswith("motioncone.")}
    by_last: dict[str, list[str]] = {}
    for i in ids:
        by_last.setdefault(i.rsplit(".", 1)[-1], []).append(i)
    missing = []
    for module in api_modules():
        mod = importlib.import_module(f"motioncone.{module}")
        if f"module-motioncone.{module}" not in documented:
            missing.append(f"motioncone.{module} (module)")
        for name in getattr(mod, "__all__", ()):
            obj = getattr(mod, name)
            if _is_type_alias(obj):
                continue  # a name for annotations, documented where it is used
            homes = [i for i in by_last.get(name, [])
                     if "." in i and _safe_is(i, obj)]
            if not homes:
                missing.append(f"motioncone.{module}.{name}")
                continue
            if dataclasses.is_dataclass(obj) and isinstance(obj, type):
                for field in dataclasses.fields(obj):
                    if not field.name.startswith("_") and \
                            not any(f"{h}.{field.name}" in ids for h in homes):
                        missing.append(f"{homes[0]}.{field.name} (field)")
    assert not missing


def _safe_is(name, obj):
    try:
        return _lookup(name) is obj
    except (ImportError, AttributeError):
        return False


def test_every_documented_constant_has_a_description(site):
    bare = []
    for path in sorted((site / "api").glob("*.html")):
        source = path.read_text()
        for m in re.finditer(r'<dl class="py data">\s*<dt[^>]*id="([^"]+)".*?</dt>\s*<dd>(.*?)'
                             r'</dd>', source, flags=re.S):
            if not re.sub(r"<[^>]+>|\s", "", m.group(2)):
                bare.append(m.group(1))
    assert not bare


def test_notebook_pages_carry_their_outputs(site):
    for nb in sorted((ROOT / "docs" / "notebooks").glob("*.ipynb")):
        page = (site / "notebooks" / f"{nb.stem}.html").read_text()
        assert "cell_output" in page, nb.name
        assert "Traceback" not in page, nb.name


def test_the_gallery_shows_every_example_and_its_figures(site):
    examples = sorted((ROOT / "examples").glob("*.py"))
    for script in examples:
        page = site / "_generated" / "gallery" / f"{script.stem}.html"
        assert page.is_file(), script.name
    pictures = (site / "_generated" / "gallery" / "pictures.html").read_text()
    assert pictures.count("<img") >= 5
