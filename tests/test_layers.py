"""The package's layers import downward only, and no two of its packages import each other.

Every ``import puppeteer.X`` / ``from puppeteer.X import ...`` in the installed package (at the
top of a module or inside a function: a late import is still a dependency) is read with ``ast``
and checked against ``LAYERS``: a package may import its own modules and packages of lower
layers, never one of its own layer or above. A cycle between packages is then impossible; the
test says so for every package pair as well, so a future layer change cannot let one in.
"""

import ast
import functools
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "puppeteer"

#: lowest first; a package sees the layers below its own (one layer's packages are peers and
#: do not import each other)
LAYERS = (
    ("__init__", "errors", "resources"),   # the version; the one exception type; the data folders
    ("configfile", "outputs", "timecode"),  # TOML files; output files that never touch inputs; SMPTE/MTC
    ("face", "inputs"),               # the face model and solver; devices -> ControlEvents
    ("mapping",),                     # control events -> face state changes
    ("render",),                      # drawing a posed mesh with moderngl
    ("pipeline",),                    # the frame composer and the frame loop around it
    ("bridge",),                      # the face state out to avatar apps (VMC, OSC)
    ("takes", "bench"),               # recording, playback, export; `puppeteer bench` (solver speed)
    ("batch",),                       # stimulus sets: many states rendered with their ground truth
    ("app",),                         # the live app (window, overlay, show, devices)
    ("cli",),                         # one module per command
    ("__main__",),
)
LAYER = {name: i for i, names in enumerate(LAYERS) for name in names}


def unit(module: str) -> str:
    """``puppeteer.app.gui.panel`` -> ``app``; the top-level package itself -> ``__init__``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def is_module(name: str) -> bool:
    return (PACKAGE / f"{name}.py").exists() or (PACKAGE / name / "__init__.py").exists()


def imports(path: Path) -> list[tuple[int, str]]:
    """(line, puppeteer module) for every import of the package in the file."""
    tree = ast.parse(path.read_text(), str(path))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names if a.name.split(".")[0] == "puppeteer"]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module \
                and node.module.split(".")[0] == "puppeteer":
            if node.module == "puppeteer":          # from puppeteer import configfile, __version__
                found += [(node.lineno, f"puppeteer.{a.name}") for a in node.names if is_module(a.name)]
                found += [(node.lineno, "puppeteer") for a in node.names if not is_module(a.name)]
            else:
                found.append((node.lineno, node.module))
    return found


@functools.cache
def edges() -> tuple[tuple[str, str, str], ...]:
    """(importing unit, imported unit, 'file:line') for every import across units (read once
    for the module's tests: parsing the whole package is seconds of CPU)."""
    out = []
    for path in sorted(PACKAGE.rglob("*.py")):
        module = ".".join(("puppeteer", *path.relative_to(PACKAGE).with_suffix("").parts))
        source = unit(module)
        for line, target in imports(path):
            if unit(target) != source:
                out.append((source, unit(target), f"{path.relative_to(PACKAGE.parent)}:{line}"))
    return tuple(out)


def test_every_unit_of_the_package_has_a_layer():
    units = {unit(".".join(("puppeteer", p.relative_to(PACKAGE).parts[0].removesuffix(".py"))))
             for p in PACKAGE.iterdir() if (p.suffix == ".py" or (p / "__init__.py").exists())}
    assert units <= set(LAYER), f"no layer for {sorted(units - set(LAYER))}"


def test_imports_go_downward_only():
    upward = [f"{where}: {source} imports {target}" for source, target, where in edges()
              if LAYER[target] >= LAYER[source]]
    assert not upward, "imports that do not go down a layer:\n" + "\n".join(upward)


def test_no_two_packages_import_each_other():
    pairs = {(s, t) for s, t, _ in edges()}
    cycles = sorted({tuple(sorted(p)) for p in pairs if p[::-1] in pairs})
    assert not cycles, f"packages importing each other: {cycles}"


def test_the_walker_sees_late_and_top_level_imports(tmp_path):
    sample = tmp_path / "m.py"
    sample.write_text("import os\nfrom puppeteer.app import live\n\ndef f():\n"
                      "    from puppeteer.takes.player import TakePlayer\n    import puppeteer.cli.main\n"
                      "from puppeteer import configfile, __version__\nfrom . import sibling\n")
    assert sorted(m for _, m in imports(sample)) == ["puppeteer", "puppeteer.app", "puppeteer.cli.main",
                                                     "puppeteer.configfile", "puppeteer.takes.player"]


@pytest.mark.parametrize("low, high", [("inputs", "takes"), ("render", "app"), ("mapping", "cli"),
                                       ("pipeline", "takes"), ("face", "render")])
def test_the_order_puts_the_model_below_what_uses_it(low, high):
    assert LAYER[low] < LAYER[high]
