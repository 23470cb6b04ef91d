"""The report rendered: Jinja2 template to HTML, WeasyPrint to PDF, with the provenance (config
hash, git commit, package versions, the machine).  The content comes from
:mod:`longtrack.report.analysis` and :mod:`longtrack.report.claims`, by role
(:mod:`longtrack.studies.roles`)."""

from __future__ import annotations

import base64
import hashlib
import html as htmllib
import importlib.metadata
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pandas as pd

from longtrack.core.machine import machine_facts
from longtrack.core.statuses import STATUS_CONTACT_LOSS, STATUSES
from longtrack.report.analysis import (
    critical_speed_table,
    dynamic_factor_table,
    failed_cases,
    fig2_peaks,
    paper_method_error,
    peak_crossing_records,
    peak_crossings,
    peak_outcome,
    phased_peaks,
    study_table,
)
from longtrack.report.bridges import bridge_summary
from longtrack.report.claims import claims
from longtrack.report.layered import layer_claim, layer_peaks
from longtrack.report.random_profiles import by_load_law, rms_summary
from longtrack.report.resistance import (
    bilinear_passages_table,
    bilinear_peaks,
    code_load_cases,
    code_load_cases_bilinear,
    elastic_range,
    fig2_bilinear_table,
    loaded_unloaded_peaks,
)
from longtrack.studies.arrow import frame_csv
from longtrack.studies.config import paper_config

__all__ = ["render_report", "report_context", "provenance", "PACKAGES"]

PACKAGES = ("longtrack", "numpy", "scipy", "pandas", "pyarrow", "snakemake", "jinja2",
            "matplotlib", "weasyprint", "pyyaml", "jsonschema", "numba", "threadpoolctl")


#: The machine's facts in the provenance table, in order: fact → its label.
MACHINE_LABELS = (("cpu", "CPU (rendered on)"), ("cores", "cores"),
                  ("architecture", "architecture"), ("numpy_simd", "NumPy SIMD level"),
                  ("blas", "BLAS"), ("numba_cpu", "Numba target CPU"), ("os", "operating system"))


def _git(*args) -> str:
    try:
        return subprocess.run(["git", *args], capture_output=True, text=True, check=True,
                              cwd=Path(__file__).parent).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def provenance(config: dict) -> dict:
    """Config hash, git commit (and whether the tree had changes), package versions, and the
    machine the report was built on (CPU, NumPy's SIMD level, BLAS kernel, Numba's target)."""
    canonical = json.dumps(config, sort_keys=True).encode()
    versions = {}
    for package in PACKAGES:
        try:
            versions[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            versions[package] = "not installed"
    commit = _git("rev-parse", "HEAD") or "unknown (not a git checkout)"
    dirty = bool(_git("status", "--porcelain", "--untracked-files=no"))
    return {"config_sha256": hashlib.sha256(canonical).hexdigest(), "git_commit": commit,
            "git_dirty": dirty, "packages": versions, "machine": machine_facts()}


def _data_uri(path: Path) -> str:
    return "data:image/svg+xml;base64," + base64.b64encode(Path(path).read_bytes()).decode()


def report_context(*, config: dict, summaries: dict[str, pd.DataFrame],
                   roles: dict[str, pd.DataFrame], seconds: dict[str, float],
                   kind_tables: dict[str, pd.DataFrame] | None = None,
                   experiments: dict[str, pd.DataFrame] | None = None) -> dict:
    """Everything the template shows but the figures: tables by role, claims, study table.

    *summaries* are the summary tables of the listed studies (by study name), *roles* the
    tables of the studies bound to the report's roles (by role), *kind_tables* the tables of
    the studies of the other kinds (:data:`longtrack.studies.kinds.STUDY_KINDS`: the
    ``irregularity:`` study's RMS table, role ``rms``) bound to their roles, *experiments*
    the tables of the experiments (:data:`longtrack.studies.experiments.EXPERIMENTS`) by name
    (among them the Fig. 2 peak cases on the bilinear track, ``fig2_bilinear``).
    """
    kind_tables = kind_tables or {}
    laws = by_load_law(kind_tables)
    experiments = experiments or {}
    readers = {**roles, **experiments}
    return {
        "critical": critical_speed_table(config),
        "dynamic": (dynamic_factor_table(roles["critical_speed"])
                    if "critical_speed" in roles else None),
        "peaks": fig2_peaks(roles["fig2"]) if "fig2" in roles else None,
        "crossings": peak_crossings(roles["fig2_bounds"]) if "fig2_bounds" in roles else None,
        "paper_error": (paper_method_error(roles["fig2"], roles["fig2_paper_method"])
                        if {"fig2", "fig2_paper_method"} <= roles.keys() else None),
        "outcome": (peak_outcome(peak_crossing_records(roles["fig2_bounds"]))
                    if "fig2_bounds" in roles else None),
        "studies": study_table(summaries, seconds),
        "failed": failed_cases(summaries),
        "claims": claims(config, {**readers, **kind_tables}),
        "total_seconds": sum(seconds.values()),
        "statuses": STATUSES,
        "phased": (phased_peaks(roles) if {"fig2", "axles_phased"} <= roles.keys() else None),
        "elastic": elastic_range(summaries),
        "loaded_unloaded": (loaded_unloaded_peaks(roles)
                            if {"fig2", "loaded_unloaded"} <= roles.keys() else None),
        "bilinear": (bilinear_peaks(readers) if {"bilinear", "linear_twin"} <= readers.keys()
                     else None),
        "code_cases": (code_load_cases(experiments["code_load_cases"])
                       if "code_load_cases" in experiments else None),
        "code_cases_bilinear": (code_load_cases_bilinear(experiments["code_load_cases_bilinear"])
                                if "code_load_cases_bilinear" in experiments else None),
        "bilinear_passages": (bilinear_passages_table(experiments["bilinear_passages"])
                              if "bilinear_passages" in experiments else None),
        "fig2_bilinear": (fig2_bilinear_table(experiments["fig2_bilinear"])
                          if "fig2_bilinear" in experiments else None),
        "track_bridge": (bridge_summary(kind_tables["track_bridge"], _bridge_study(config))
                         if "track_bridge" in kind_tables else None),
        "rms_summary": rms_summary(laws["rms"]) if "rms" in laws else None,
        "rms_wheel_track": (_rms_wheel_track(laws["rms_wheel_track"])
                            if "rms_wheel_track" in laws else None),
        "laws": {role: ", ".join(sorted(map(str, frame["load_law"].unique())))
                 for role, frame in roles.items() if "load_law" in frame},
        "wheel_track": ({"vehicle": config["vehicle"], "track": config["track_vertical"]}
                        if "fig2_wheel_track" in roles else None),
        "layers": ({"peaks": layer_peaks(roles["fig2"], roles["fig2_two_layer"]),
                    "claim": layer_claim(config, roles),
                    "track": roles["fig2_two_layer"].iloc[0][["kf", "cf", "ms", "m"]].to_dict()}
                   if {"fig2", "fig2_two_layer"} <= roles.keys() else None),
    }


#: Most columns of a table on the page (A4 at the report's font); a wider one is transposed
#: when it has few rows, else split into parts that each repeat its text columns.
MAX_TABLE_COLUMNS = 8
#: Most rows of a table to transpose (they become its columns).
MAX_TRANSPOSED_ROWS = MAX_TABLE_COLUMNS - 1


def table_parts(frame: pd.DataFrame) -> list[pd.DataFrame]:
    """*frame* as tables of at most :data:`MAX_TABLE_COLUMNS` columns: itself; transposed (a
    column per row, named by its text cells, a row per numeric column) if it has at most
    :data:`MAX_TRANSPOSED_ROWS` rows; else split, each part its text columns and some of the
    numeric ones."""
    if len(frame.columns) <= MAX_TABLE_COLUMNS:
        return [frame]
    text = [column for column in frame.columns if frame[column].dtype == object]
    numbers = [column for column in frame.columns if column not in text]
    if len(frame) <= MAX_TRANSPOSED_ROWS and text:
        names = [", ".join(str(row[column]) for column in text) for _, row in frame.iterrows()]
        return [pd.DataFrame({"": numbers, **{name: frame[numbers].iloc[index].tolist()
                                               for index, name in enumerate(names)}})]
    room = max(1, MAX_TABLE_COLUMNS - len(text))
    return [frame[text + numbers[start:start + room]] for start in range(0, len(numbers), room)]


def _write_data(tables: dict[str, pd.DataFrame], folder: Path, files: dict[str, Path]) -> None:
    """Each table as ``<name>.csv`` in *folder*, and a copy of each of *files* (name → CSV)
    as ``<name>.csv``, written beside it and renamed into place."""
    temporary = folder.with_name(f".{folder.name}.tmp")
    shutil.rmtree(temporary, ignore_errors=True)
    temporary.mkdir(parents=True)
    for name, frame in tables.items():
        (temporary / f"{name}.csv").write_bytes(frame_csv(frame))
    for name, path in files.items():
        shutil.copyfile(path, temporary / f"{name}.csv")
    shutil.rmtree(folder, ignore_errors=True)
    os.replace(temporary, folder)


def config_changes(config: dict) -> list[tuple[str, object, object]]:
    """(key, value used, the paper's value) of every key of the paper's sections
    (:func:`~longtrack.studies.config.paper_config`) the config sets otherwise, dotted; the
    mass variants where their masses differ (their names are the config's own)."""
    def flat(value, prefix=""):
        if isinstance(value, dict):
            return {key: item for name, sub in value.items()
                    for key, item in flat(sub, f"{prefix}{name}.").items()}
        return {prefix[:-1]: value}

    defaults = paper_config()
    masses = defaults.pop("mass_variants_kg_m")
    paper = flat(defaults)
    used = flat({section: config.get(section) for section in defaults})
    changes = [(key, used.get(key), value) for key, value in paper.items()
               if used.get(key) != value]
    own = config.get("mass_variants_kg_m") or {}
    if sorted(own.values()) != sorted(masses.values()):  # names are the config's own
        changes.append(("mass_variants_kg_m", own, sorted(masses.values())))
    return changes


def _numbered(template, context: dict) -> str:
    """The report rendered twice: first to find its sections (``<section id>`` with an
    ``<h2>``, in order, but those of class ``unnumbered``) and figures, then with their numbers
    (``sections``: anchor → number; ``figure_numbers``: figure → number, as the stylesheet's
    counter numbers them) and the table of contents (``contents``)."""
    draft = template.render(**context, sections={}, contents=[], figure_numbers={})
    found = re.findall(r'<section id="([\w-]+)">\s*<h2>([^<]*)</h2>', draft)
    sections = {anchor: number for number, (anchor, _) in enumerate(found, start=1)}
    contents = [(anchor, f"{sections[anchor]}. {htmllib.unescape(title).strip()}")
                for anchor, title in found]
    figure_numbers = {name: number for number, name in enumerate(
        re.findall(r'<figure id="figure-(\w+)"', draft), start=1)}
    return template.render(**context, sections=sections, contents=contents,
                           figure_numbers=figure_numbers)


def _bridge_study(config: dict) -> dict:
    """The config section of the ``bridges:`` study bound to the role ``track_bridge``."""
    from longtrack.studies.kinds import bind_kind_roles

    return config["bridges"][bind_kind_roles(config, "bridges")["track_bridge"]]


def _rms_wheel_track(table: pd.DataFrame) -> dict:
    """The wheel–track law's RMS rows for the report's prose: their summary and contact loss."""
    return {**rms_summary(table),
            "contact_loss": int((table["status"] == STATUS_CONTACT_LOSS).sum()),
            "load_per_profile": float(table["load_per_profile"].max()),
            "axle_force_rms": (float(table["axle_force_rms"].min()),
                               float(table["axle_force_rms"].max()))}


def render_report(*, config: dict, summaries: dict[str, pd.DataFrame],
                  roles: dict[str, pd.DataFrame], seconds: dict[str, float],
                  figures: dict[str, tuple[Path, str]], template: Path, css: Path,
                  html_path: Path, pdf_path: Path, built: str, config_path: Path | None = None,
                  data_path: Path | None = None, figure_data: dict[str, Path] | None = None,
                  kind_tables: dict[str, pd.DataFrame] | None = None,
                  experiments: dict[str, pd.DataFrame] | None = None,
                  solved_on: list[str] | None = None) -> None:
    """Render the HTML report from *template* and the same HTML to PDF with WeasyPrint, the
    config as used to *config_path* (YAML) and every named table as CSV in the folder
    *data_path* (with each figure's data, *figure_data*: name → its CSV, as
    ``figure-<name>.csv``), if given; each written to a temporary name and renamed, so a failed run
    leaves no half-written report.

    *figures* maps a figure name to its SVG file and caption."""
    import jinja2
    import weasyprint
    import yaml

    context = {
        **report_context(config=config, summaries=summaries, roles=roles, seconds=seconds,
                         kind_tables=kind_tables, experiments=experiments),
        "config": config,
        "config_changes": config_changes(config),
        "provenance": provenance(config),
        "machine_labels": MACHINE_LABELS,
        "solved_on": solved_on or [],
        "built": built,
        "figures": {name: {"name": name, "src": _data_uri(path), "caption": caption}
                    for name, (path, caption) in figures.items()},
        "css": Path(css).read_text(),
    }
    environment = jinja2.Environment(loader=jinja2.FileSystemLoader(Path(template).parent),
                                     autoescape=True, undefined=jinja2.StrictUndefined)
    environment.globals["table_parts"] = table_parts
    data = {"claims": pd.DataFrame(context["claims"])}

    def keep(name: str, frame: pd.DataFrame) -> str:
        data[name] = frame
        return ""

    environment.globals["keep"] = keep
    html = _numbered(environment.get_template(Path(template).name), context)
    for path in (html_path, pdf_path):
        Path(path).parent.mkdir(parents=True, exist_ok=True)
    if data_path is not None:
        _write_data(data, Path(data_path), {f"figure-{name}": path for name, path
                                            in (figure_data or {}).items()})
    if config_path is not None:
        temporary = Path(config_path).with_name(f".{Path(config_path).name}.tmp")
        temporary.write_text(yaml.safe_dump(config, sort_keys=False, allow_unicode=True,
                                            default_flow_style=None, width=95),
                             encoding="utf-8")
        os.replace(temporary, config_path)
    temporary_html = Path(html_path).with_name(f".{Path(html_path).name}.tmp")
    temporary_pdf = Path(pdf_path).with_name(f".{Path(pdf_path).name}.tmp")
    try:
        temporary_html.write_text(html, encoding="utf-8")
        weasyprint.HTML(string=html, base_url=str(Path(template).parent)).write_pdf(
            temporary_pdf)
        os.replace(temporary_html, html_path)
        os.replace(temporary_pdf, pdf_path)
    finally:
        temporary_html.unlink(missing_ok=True)
        temporary_pdf.unlink(missing_ok=True)
