"""The library's layering: each package imports only from the layers below it, and no module
imports itself back through others (imports inside functions count too)."""

import ast
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "longtrack"

#: Layer of each top-level part of the package, lowest first; a part may import from a lower
#: layer and, within itself, from its own modules.
LAYERS = {
    "core": 0,
    "loads": 1,
    "solvers": 2, "irregularity": 2,
    "api": 3,
    "studies": 4,
    "report": 5,
    "workflow": 6,
    "": 7,  # the package's facade, longtrack/__init__.py
    "cli": 8,
}
#: Longest module, in lines, but for the documented exceptions.
MAX_LINES = 400
LONG_MODULES: set[str] = set()


def _module(path: Path) -> str:
    parts = path.relative_to(PACKAGE).with_suffix("").parts
    parts = parts[:-1] if parts[-1] == "__init__" else parts
    return ".".join(("longtrack", *parts))


def _part(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def _graph() -> dict[str, set[str]]:
    modules = {_module(path): path for path in PACKAGE.rglob("*.py")}
    graph = {}
    for name, path in modules.items():
        found = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level:
                raise AssertionError(f"{path}: relative import; write longtrack.… in full")
            targets = ([alias.name for alias in node.names] if isinstance(node, ast.Import)
                       else [node.module, *(f"{node.module}.{alias.name}" for alias in node.names)]
                       if isinstance(node, ast.ImportFrom) else [])
            found |= {target for target in targets if target in modules and target != name}
        graph[name] = found
    return graph


def test_no_module_imports_from_a_higher_layer():
    upward = [(module, target) for module, targets in _graph().items() for target in targets
              if _part(target) != _part(module)
              and LAYERS[_part(target)] >= LAYERS[_part(module)]]
    assert upward == []


def test_every_part_of_the_package_has_a_layer():
    assert {_part(_module(path)) for path in PACKAGE.rglob("*.py")} == set(LAYERS)


def test_no_import_cycles():
    graph = _graph()
    state: dict[str, int] = {}
    cycles = []

    def visit(module, trail):
        state[module] = 1
        for target in sorted(graph[module]):
            if state.get(target) == 1:
                cycles.append([*trail[trail.index(target):], target])
            elif target not in state:
                visit(target, [*trail, target])
        state[module] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module, [module])
    assert cycles == []


@pytest.mark.parametrize("path", [path for path in sorted(PACKAGE.rglob("*.py"))
                                  if str(path.relative_to(PACKAGE)) not in LONG_MODULES],
                         ids=lambda path: str(path.relative_to(PACKAGE)))
def test_no_module_is_longer_than_the_limit(path):
    assert len(path.read_text().splitlines()) <= MAX_LINES


def test_the_layer_rule_fails_on_an_upward_import(tmp_path, monkeypatch):
    """The check itself: a core module that imports the study layer is caught."""
    fake = tmp_path / "longtrack"
    for part in ("core", "studies"):
        (fake / part).mkdir(parents=True)
        (fake / part / "__init__.py").write_text("")
    (fake / "__init__.py").write_text("")
    (fake / "core" / "model.py").write_text("from longtrack.studies.grid import x\n")
    (fake / "studies" / "grid.py").write_text("from longtrack.core.model import y\n")
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", fake)
    with pytest.raises(AssertionError):
        test_no_module_imports_from_a_higher_layer()
    with pytest.raises(AssertionError):
        test_no_import_cycles()


def test_the_report_only_reads():
    """The report's modules import no solver, no entry point and nothing that solves a case
    (the grid, the experiments, the RMS integral): every number they show comes from a table a
    rule made."""
    solving = ("longtrack.api", "longtrack.solvers", "longtrack.irregularity",
               "longtrack.studies.grid", "longtrack.studies.experiments",
               "longtrack.studies.fig2_bilinear", "longtrack.studies.convergence",
               "longtrack.studies.cancellation", "longtrack.studies.irregularity")
    found = [(module, target) for module, targets in _graph().items()
             if _part(module) == "report" for target in targets
             if target.startswith(solving)]
    assert found == []


def test_no_status_name_is_written_outside_its_registry():
    """#32: statuses lived in four parallel structures and 'ok' was a literal 12 times.  Each
    status is now one row of core.statuses.STATUS_TABLE (meaning, advice, exit code), and no
    module of the library or script writes a status's name as a string of its own: they take
    the STATUS_* names (docstrings and comments may name them in prose; a parameter column of
    the same name, ``contact_loss``, is a column, not the status)."""
    import io
    import tokenize

    from longtrack.core.parameters import PARAMETERS
    from longtrack.core.statuses import STATUS_TABLE

    statuses = set(STATUS_TABLE) - {parameter.column for parameter in PARAMETERS.values()}
    names = {repr(name) for name in statuses} | {f'"{name}"' for name in statuses}
    found = []
    root = PACKAGE.parents[1]
    for path in [*sorted(PACKAGE.rglob("*.py")), *sorted((root / "scripts").glob("*.py"))]:
        if path.name == "statuses.py":
            continue
        tokens = tokenize.generate_tokens(io.StringIO(path.read_text()).readline)
        found += [f"{path.relative_to(root)}:{token.start[0]} {token.string}"
                  for token in tokens if token.type == tokenize.STRING and token.string in names]
    assert not found, found
    assert len(STATUS_TABLE) == 14
    assert len({status.exit_code for status in STATUS_TABLE.values()}) == 14


def test_the_report_groups_by_the_parameter_tables_axes_never_by_a_list_of_names():
    """No ``groupby([...])`` of literal names in the library: the report's curves come from
    longtrack.report.curves (every study axis but those a curve runs along), so that a new
    axis cannot be merged silently into another curve."""
    import re

    package = Path(__file__).resolve().parents[1] / "src" / "longtrack"
    literal = re.compile(r"groupby\(\s*\[\s*[\"']")
    found = [f"{path.relative_to(package)}:{number}"
             for path in sorted(package.rglob("*.py"))
             for number, line in enumerate(path.read_text().splitlines(), start=1)
             if literal.search(line)]
    assert found == []
