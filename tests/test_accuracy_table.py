"""README's "Accuracy, as tested" is true: every row names a test that exists and asserts the
row's figure as written, and every figure a test asserts through ``accuracy.stated`` has a row."""

import ast
import functools
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _rows() -> list[tuple[str, str, str]]:
    """(asserted as, test file, test function) of each row of the table."""
    text = (ROOT / "README.md").read_text()
    section = text.split("## Accuracy, as tested", 1)[1].split("\n## ", 1)[0]
    rows = []
    for line in section.splitlines():
        cells = [cell.strip() for cell in re.split(r"(?<!\\)\|", line)[1:-1]]
        if len(cells) == 5 and cells[4].startswith("`tests/"):
            path, name = cells[4].strip("`").split("::")
            rows.append((cells[3].strip("`"), path, name))
    return rows


@functools.cache
def _functions(path: str) -> dict[str, str]:
    """Each function of the test file at *path* by name: the lines of its definition (read
    once per file; ``ast.get_source_segment`` splits the whole file again for each)."""
    source = (ROOT / path).read_text()
    lines = source.splitlines(keepends=True)
    return {node.name: "".join(lines[node.lineno - 1:node.end_lineno])
            for node in ast.walk(ast.parse(source)) if isinstance(node, ast.FunctionDef)}


def test_every_row_names_a_test_that_asserts_its_figure():
    rows = _rows()
    assert len(rows) >= 20
    for asserted, path, name in rows:
        functions = _functions(path)
        assert name in functions, f"{path}::{name} does not exist"
        assert asserted in functions[name], f"{path}::{name} does not assert {asserted}"


def test_every_stated_figure_has_a_row():
    listed = {(asserted, path, name) for asserted, path, name in _rows()}
    for path in sorted(set((ROOT / "tests").glob("test_*.py")) - {Path(__file__)}):
        relative = f"tests/{path.name}"
        for name, source in _functions(relative).items():
            for figure in re.findall(r"stated(?:_at_least)?\([^)]*\)", source):
                assert (figure, relative, name) in listed, f"{relative}::{name}: {figure}"
