"""The Snakemake workflow: dry run, lint, a small config end to end, the report's contents."""

import html
import html.parser
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
import yaml
from pypdf import PdfReader

import longtrack as lt
from longtrack.core.cases import Cases

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
SMALL_STUDIES = {
    "fig1": {"speed_kmh": [200], "k_kN_m2": [6000], "c_Ns_m2": [9033], "Ls_m": [0.75],
             "mass": ["rails_and_sleepers"], "profiles": True,
             "profile_xi_m": {"start": -390.0, "stop": 390.0, "step": 1.0}},
    "fig2": {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033, 75000],
             "Ls_m": {"start": 0.3, "stop": 1.2, "num": 10},
             "mass": ["rails_and_sleepers", "rails_only"], "chunk_size": 15},
    "fig2_paper_method": {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033],
                          "Ls_m": [0.5, 0.75, 1.0], "mass": ["rails_only"],
                          "solver": "spectral", "spectral_paper_mode": True},
    "critical_speed": {"speed_kmh": {"start": 0, "stop": 300, "step": 100},
                       "k_kN_m2": [6000], "c_Ns_m2": [0], "Ls_m": [1.0],
                       "mass": ["rails_and_sleepers"]},
    "grid": {"speed_kmh": {"start": 50, "stop": 300, "num": 4}, "k_kN_m2": [6000],
             "c_Ns_m2": [9033], "Ls_m": [0.5, 1.0, 1.5], "mass": ["rails_and_sleepers"],
             "chunk_size": 4},
    "fig2_bounds": {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033, 30000, 75000],
                    "Ls_m": {"start": 0.3, "stop": 1.2, "num": 10}, "mass": ["rails_only"]},
    "map": {"speed_kmh": {"start": 50, "stop": 300, "num": 3}, "k_kN_m2": [6000],
            "c_Ns_m2": [9033], "Ls_m": [0.5, 1.0], "mass": ["rails_and_sleepers", "rails_only"]},
    "axles": {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033, 75000],
              "Ls_m": {"start": 0.3, "stop": 1.2, "num": 10},
              "mass": ["rails_and_sleepers", "rails_only"], "load": "axles"},
    "axles_phased": {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033, 75000],
                     "Ls_m": {"start": 0.3, "stop": 1.2, "num": 10},
                     "mass": ["rails_and_sleepers", "rails_only"], "load": "axles_phased"},
    "distributed_phased": {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033],
                           "Ls_m": {"start": 0.3, "stop": 1.2, "num": 10},
                           "mass": ["rails_only"], "load": "distributed_phased"},
    "loaded_unloaded": {"speed_kmh": [60], "k_kN_m2": [10000], "c_Ns_m2": [9033],
                        "Ls_m": {"start": 0.3, "stop": 1.2, "num": 10},
                        "mass": ["rails_only"], "foundation": "loaded_unloaded",
                        "loaded_track": {"k_kN_m2": 30000}},
    "bilinear": {"speed_kmh": [60], "k_kN_m2": [10000], "c_Ns_m2": [9033],
                 "Ls_m": [0.4, 0.5], "mass": ["rails_only"], "solver": "nonlinear",
                 "load": ["uniform", "axles_phased"],
                 "foundation": "bilinear", "loaded_track": {"k_kN_m2": 30000},
                 "chunk_size": 2},
    "fig2_wheel_track": {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033, 75000],
                         "Ls_m": {"start": 0.3, "stop": 1.2, "num": 10},
                         "mass": ["rails_and_sleepers", "rails_only"],
                         "load_law": "wheel_track"},
    "map_wheel_track": {"speed_kmh": [60, 160, 300], "k_kN_m2": [6000], "c_Ns_m2": [9033],
                        "Ls_m": [0.1, 0.75, 5.0], "mass": ["rails_and_sleepers"],
                        "load_law": "wheel_track"},
    "fig2_two_layer": {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033],
                       "Ls_m": {"start": 0.3, "stop": 1.2, "num": 10},
                       "mass": ["rails_and_sleepers"], "foundation": "two_layer"},
    "map_two_layer": {"speed_kmh": [50, 300], "k_kN_m2": [6000], "c_Ns_m2": [9033],
                      "Ls_m": [0.5, 1.0], "mass": ["rails_and_sleepers"],
                      "foundation": "two_layer"},
    "kf_map_two_layer": {"speed_kmh": [60], "k_kN_m2": [6000], "c_Ns_m2": [9033],
                         "Ls_m": {"start": 0.3, "stop": 1.2, "num": 4},
                         "mass": ["rails_and_sleepers"], "kf_N_m2": [3e7, 1e9],
                         "foundation": "two_layer"},
    "extra": {"speed_kmh": [100, 20000], "k_kN_m2": [5000], "c_Ns_m2": [20000],
              "Ls_m": [0.6], "mass": ["rails_only"], "default": False},
}

# The Fig. 2 peak cases on the bilinear track: a short passage on a coarse grid, the periodic
# state on 32 phases (half the default's time).
SMALL_FIG2_BILINEAR = {"travel_m": [30.0], "dx_m": 1.0, "phases": 32}
# The report's sweep of the paper's discretisation and its cancellation map, a few points each.
SMALL_EXPERIMENTS = {"convergence": {"periods_m": [500, 780, 1500], "modes": [250, 1000, 4000]},
                     "cancellation": {"wheelbase_over_Ls": [0.5, 1.0, 1.5, 2.0],
                                      "pivot_over_Ls": [20.0, 20.5, 21.0]}}

# Two bridges of the report's track–bridge section (its figure, its checks in the prose).
SMALL_BRIDGES = {"track_bridge": {"deck_length_m": [30, 120], "bearing_stiffness_N_m": [3.0e+8],
                                  "deck_dT_K": [35], "spacing_m": 1.0}}
SMALL_IRREGULARITY = {
    "rms": {"speed_kmh": [60, 300], "k_kN_m2": [6000], "c_Ns_m2": [9033],
            "mass": ["rails_and_sleepers"], "spectrum": ["german_low", "fra_5"],
            "band": ["D1", "short"], "short_wave_band_m": [0.5, 3.0],
            "load_law": ["contact_spring", "wheel_track"]},
}


def copy_workflow(target: Path) -> None:
    for name in ("Snakefile", "workflow", "scripts", "report", "profiles"):
        source = ROOT / name
        if source.is_dir():
            shutil.copytree(source, target / name)
        else:
            shutil.copy(source, target / name)
    (target / "config").mkdir()
    shutil.copy(ROOT / "config" / "schema.yaml", target / "config" / "schema.yaml")
    shutil.copy(ROOT / "config" / "config.yaml", target / "config" / "config.yaml")


def snakemake(directory: Path, *args, check=True):
    process = subprocess.run([*SNAKEMAKE, "--cores", "2", *args], cwd=directory,
                             capture_output=True, text=True)
    if check and process.returncode != 0:
        raise AssertionError(process.stdout[-3000:] + process.stderr[-3000:])
    return process


def test_dry_run_of_the_default_config_passes():
    process = snakemake(ROOT, "-n", "--forceall", "--quiet", "rules")
    assert "report" in process.stdout + process.stderr


def test_lint_passes():
    process = snakemake(ROOT, "--lint", check=False)
    assert process.returncode == 0, process.stdout + process.stderr


def test_summary_agrees_with_direct_library_calls(small_run):
    summary = pd.read_parquet(small_run / "results" / "fig2" / "summary.parquet")
    assert len(summary) == 40 and list(summary["status"].unique()) == ["ok"]
    assert summary["case_id"].is_unique
    for row in summary.sample(6, random_state=0).itertuples():
        track = lt.Track(2.1e11, 0.015374, row.m, row.k, row.c)
        solution = lt.solve(track, lt.PAPER_TRAIN, 60 / 3.6,
                            lt.Imperfection(row.Ls, 10e-6, 1.2e9, 0.2))
        assert row.u_total_max == pytest.approx(solution.u_total_max, rel=1e-12)
        assert row.N_total_max == pytest.approx(solution.N_total_max, rel=1e-12)
        assert row.omega == pytest.approx(solution.omega, rel=1e-12)
    schema = pq.read_schema(small_run / "results" / "fig2" / "summary.parquet")
    assert schema.field("u_total_max").metadata[b"unit"] == b"m"
    assert schema.field("speed_kmh").metadata[b"unit"] == b"km/h"


def test_non_default_study_builds_on_request_with_status(small_run):
    extra = pd.read_parquet(small_run / "results" / "extra" / "summary.parquet")
    assert list(extra["status"]) == ["ok", "supercritical"]
    assert np.isnan(extra["u_total_max"].iloc[1])
    expected = lt.summarise_cases(Cases.from_model(
        lt.Track(2.1e11, 0.015374, 120.0, 5e6, 20000.0), lt.PAPER_TRAIN, 100 / 3.6,
        lt.Imperfection(0.6, 10e-6, 1.2e9, 0.2)))
    assert extra["u_total_max"].iloc[0] == pytest.approx(expected["u_total_max"][0], rel=1e-12)


def test_bilinear_study_is_the_library_solver_and_reaches_the_report(small_run):
    """The bilinear study through Snakemake (two chunks): each row equals the nonlinear
    solver's for that case, bit for bit; the creep column is in metres; the report shows the
    comparison with the loaded/unloaded rows and the claim."""
    from longtrack.solvers.options import NonlinearOptions
    path = small_run / "results" / "bilinear" / "summary.parquet"
    table = pd.read_parquet(path)
    assert len(table) == 4 and set(table["solver"]) == {"nonlinear"}
    assert pq.read_schema(path).field("residual_creep").metadata[b"unit"] == b"m"
    row = table[(table["Ls"] == 0.5) & (table["load"] == "uniform")].iloc[0]
    case = Cases.from_model(lt.Track(2.1e11, 0.015374, lt.MASS_VARIANTS["rails_only"], 1e7,
                                     9033.0), lt.PAPER_TRAIN, 60 / 3.6,
                            lt.Imperfection(0.5, 10e-6, 1.2e9, 0.2))
    case = Cases(**{**{name: getattr(case, name) for name in case.__dataclass_fields__},
                    "loaded_stiffness": 3e7})
    expected = lt.summarise_cases(case, "nonlinear",
                                  options=NonlinearOptions(travel=500.0, grid_spacing=1.0))
    assert row["status"] == expected["status"][0]
    for column in ("u_total_max", "N_total_max", "residual_creep", "period_change"):
        assert row[column] == expected[column][0], column
    text = (small_run / "results" / "report" / "report.html").read_text()
    assert "imperfections is significant (section 6), on the code&#39;s bilinear track" in text
    assert "<th>bilinear / linear</th>" in text and "<th>largest residual creep [mm]</th>" in text


def test_rms_table_has_units_and_equals_the_library(small_run):
    """The irregularity study's table: one row per speed × band × spectrum × load law, SI
    columns with their units, each row of the paper's law the library's rms_response for that
    case."""
    from longtrack.irregularity.rms import rms_response
    from longtrack.irregularity.spectra import SPECTRA, band
    path = small_run / "results" / "irregularity" / "rms.parquet"
    everything = pd.read_parquet(path)
    assert len(everything) == 16 and list(everything["load_law"].unique()) == [
        "contact_spring", "wheel_track"]
    table = everything[everything["load_law"] == "contact_spring"]
    assert len(table) == 8 and set(table["status"]) == {"ok"}
    schema = pq.read_schema(path)
    for column, unit in (("u_rms_max", "m"), ("N_rms_max", "N"), ("profile_rms", "m"),
                         ("speed_kmh", "km/h"), ("load_per_profile", "N/m^2")):
        assert schema.field(column).metadata[b"unit"] == unit.encode()
    row = table[(table["speed_kmh"] == 300) & (table["band"] == "short")
                & (table["spectrum"] == "fra_5")].iloc[0]
    case = Cases.from_model(lt.Track(2.1e11, 0.015374, 653.3, 6e6, 9033.0), lt.PAPER_TRAIN,
                            300 / 3.6)
    expected = rms_response(case, lt.LOADS["axles_phased"].build(185.0, None),
                            [SPECTRA["fra_5"]], band("short", (0.5, 3.0)), 0.2 * 2 * 1.2e9)
    assert row["u_rms_max"] == pytest.approx(expected.u_rms_max[0], rel=1e-12)
    assert row["N_peak"] == pytest.approx(3 * expected.N_rms_max[0], rel=1e-12)
    text = (small_run / "results" / "report" / "report.html").read_text()
    assert "Random track irregularity" in text and "RMS response to random vertical" in text
    assert "for random track irregularity (beyond the paper)" in text


def test_profiles_are_written_in_long_format(small_run):
    profiles = pd.read_parquet(small_run / "results" / "fig1" / "profiles.parquet")
    assert len(profiles) == 781
    assert np.allclose(profiles["envelope_upper"],
                       profiles["u_static"] + np.hypot(profiles["U_c"], profiles["U_s"]))


class _Images(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.images, self.figures, self.headings, self._in_h2 = [], [], [], False

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "img":
            self.images.append(attrs)
        if tag == "figure":
            self.figures.append(attrs.get("id"))
        self._in_h2 = tag == "h2"

    def handle_data(self, data):
        if self._in_h2:
            self.headings.append(data.strip())
            self._in_h2 = False


SECTIONS = ["What was computed and why", "The model", "The paper's figures reproduced",
            "Unstated inputs bounded", "Numerics exposed", "Critical speed", "Beyond the paper",
            "Wheels at their own phase", "The varying load a real wheel makes",
            "The track's resistance as the code defines it", "Is one layer enough?",
            "Track–bridge interaction (UIC 774-3)", "Paper versus reproduction", "Studies",
            "Provenance"]


def test_the_html_report_opens_with_the_claims_and_contents_that_link_every_section(small_run):
    """The summary's table has a row per claim of the claims section, with the same verdicts;
    the contents link every numbered section, in order; every table has a caption."""
    text = (small_run / "results" / "report" / "report.html").read_text()
    summary = text.split('<section id="summary"', 1)[1].split("</section>", 1)[0]
    claims = text.split('<section id="claims">', 1)[1].split("</section>", 1)[0]
    verdicts = re.compile(r'<td class="verdict (\w+)">')
    assert verdicts.findall(summary) == verdicts.findall(claims) != []
    assert '<div class="summary-figure">' in summary and "Figure 2, section 3" in summary
    contents = text.split('<nav id="contents">', 1)[1].split("</nav>", 1)[0]
    linked = re.findall(r'<a href="#([\w-]+)">(\d+)\. ', contents)
    sections = re.findall(r'<section id="([\w-]+)">\s*<h2>(\d+)\. ', text)
    assert linked == sections and len(sections) >= 12
    assert [int(number) for _, number in sections] == list(range(1, len(sections) + 1))
    tables = re.findall(r"<table[^>]*>\s*(<caption>)?", text)
    assert tables and all(tables), f"{tables.count('')} of {len(tables)} tables lack a caption"
    for table in re.findall(r"<table.*?</table>", text, re.S):  # no wall of numbers
        header = re.search(r"<tr>(.*?)</tr>", table, re.S).group(1)
        assert table.count("<tr") - 1 <= 25 and header.count("<t") <= 8, table[:200]
    used = yaml.safe_load((small_run / "results" / "report" / "config_used.yaml").read_text())
    assert set(used["studies"]) == set(SMALL_STUDIES) and 'href="config_used.yaml"' in text
    linked = sorted(set(re.findall(r'href="data/([\w-]+)\.csv"', text)))
    folder = small_run / "results" / "report" / "data"
    written = sorted(path.stem for path in folder.glob("*.csv"))
    assert linked == written and "claims" in linked and len(linked) >= 8
    claims_csv = pd.read_csv(folder / "claims.csv")
    assert list(claims_csv["verdict"]) == verdicts.findall(claims)


def test_every_figure_csv_names_each_number_with_its_parquet_unit(small_run):
    """#31: the figure CSVs carried bare SI names and no units (the Parquet has them).  Each
    float column of every ``figure-*.csv`` is ``name [unit]``, its unit the one the Parquet
    tables give that column ('-' for a ratio); only text and integer ids go without one."""
    from longtrack.studies.tables import table_units

    units, floats, others = {}, set(), set()
    for path in (small_run / "results").glob("*/*.parquet"):
        units.update(table_units(path))
        for field in pq.read_schema(path):
            (floats if pa.types.is_floating(field.type) else others).add(field.name)
    floats -= others  # a float wherever it appears (a count is an integer in some tables)
    figures = sorted((small_run / "results" / "report" / "data").glob("figure-*.csv"))
    assert len(figures) >= 5
    for path in figures:
        for column in pd.read_csv(path, nrows=0).columns:
            named = re.fullmatch(r"(\S+) \[(.+)\]", column)
            assert named or column not in floats, (path.name, column)
            if named:
                assert named.group(2) == units[named.group(1)], (path.name, column)


def test_each_brief_result_is_short_and_taken_from_its_claims_full_numbers(small_run):
    """The summary's "longtrack finds" is a claim's brief: at most 60 characters, and every
    number in it is one its full finding or inputs state (so the brief cannot say what the
    claims section does not)."""
    claims = pd.read_csv(small_run / "results" / "report" / "data" / "claims.csv")
    number = re.compile(r"\d+(?:\.\d+)?")
    for claim in claims.itertuples():
        assert len(claim.brief) <= 60, claim.brief
        stated = set(number.findall(f"{claim.ours} {claim.inputs}"))
        assert set(number.findall(claim.brief)) <= stated, (claim.brief, claim.ours)
    text = (small_run / "results" / "report" / "report.html").read_text()
    summary = text.split('<section id="summary"', 1)[1].split("</section>", 1)[0]
    shown = re.findall(r"<tr><td>[^<]*</td><td>([^<]*)</td>", summary)
    assert [html.unescape(brief) for brief in shown] == list(claims["brief"])


def test_html_report_parses_and_names_every_figure(small_run):
    text = (small_run / "results" / "report" / "report.html").read_text()
    parser = _Images()
    parser.feed(text)
    assert parser.figures == [f"figure-{name}" for name in
                              ("fig1", "fig2", "peak_bounds", "convergence", "dynamic_factor",
                               "map_displacement", "map_force", "loads", "phased", "cancellation",
                               "rms", "rms_wheel_track", "wheel_track_load", "fig2_laws",
                               "significance_map", "passage_approach", "fig2_layers",
                               "map_layers", "kf_map_layers", "bridges", "bridge_profiles")]
    assert all(image["src"].startswith("data:image/svg+xml;base64,") for image in parser.images)
    for section in SECTIONS:
        assert any(section in heading for heading in parser.headings), section
    assert "http" not in text.split("<body>")[0]  # nothing fetched from a network


def test_the_track_bridge_section_gives_its_tables_checks(small_run):
    """The report's section "Track–bridge interaction" says what the small run's bridges
    table holds: its rows, its ok rows, each check's passes and the longest deck passing every
    check per bearing stiffness (report.bridges.bridge_summary of the table, tested by hand
    in test_track_bridge.py), and draws the table's figure."""
    from longtrack.core.bridge import RESISTANCE_PRESETS, UIC60_RAILS_AREA, breathing_end
    from longtrack.report.bridges import bridge_summary
    from longtrack.studies.paths import PATHS

    table = pd.read_parquet(small_run / "results" / "bridges" / "track_bridge.parquet")
    summary = bridge_summary(table)
    text = (small_run / "results" / "report" / "report.html").read_text()
    section = " ".join(text.split('<section id="track-bridge">', 1)[1].split("</section>", 1)[0]
                       .split())
    assert f"Of {summary['rows']} bridges" in section
    assert f"{summary['ok_rows']} are <em>ok</em>" in section
    for check in summary["checks"].values():
        assert f"{check['meaning']}: {check['passed']} of {summary['ok_rows']} pass" in \
            html.unescape(section)
    for stiffness, length in summary["longest_passing"].items():
        shown = "none of these" if length is None else f"{length:g} m"
        assert f"K = {stiffness / 1e6:g} MN/m: {shown}" in section
    assert 'id="figure-bridges"' in section and summary["rows"] == 2
    # the rail stress along the track of its governing bridge (the longer deck), drawn
    profiles = pd.read_parquet(small_run / PATHS["experiment"].format(
        experiment="bridge_profiles"))
    governing = table.iloc[int(profiles["row"].iloc[0])]
    assert governing["deck_length"] == 120.0
    assert profiles["combined_compression"].min() == \
        -governing["rail_stress_compression_max_combined"]
    assert 'id="figure-bridge_profiles"' in section and "governing bridge" in section
    # the breathing rail end, heated 50 K on the code's ballast: its closed form
    end = breathing_end(210e9 * UIC60_RAILS_AREA, 1.2e-5, 50.0,
                        RESISTANCE_PRESETS["ballasted"][0])
    assert (f"on the ballasted resistance the last {end.breathing_length:.1f} m slip and the "
            f"end moves {end.end_displacement * 1e3:.1f} mm") in section
    assert round(end.breathing_length, 1) == 78.7  # docs/model.md's number


def test_pdf_report_has_pages_and_sections(small_run):
    reader = PdfReader(small_run / "results" / "report" / "report.pdf")
    assert len(reader.pages) >= 4
    text = " ".join(page.extract_text() for page in reader.pages)
    for section in SECTIONS:
        assert section in text, section


def test_second_run_does_nothing(small_run):
    process = snakemake(small_run, "--profile", "profiles/default", "-n")
    assert "Nothing to be done" in process.stdout + process.stderr


def test_changing_one_study_reruns_only_it_and_what_reads_it(small_run, tmp_path):
    directory = tmp_path / "copy"
    shutil.copytree(small_run, directory, symlinks=True)
    config_path = directory / "config" / "config.yaml"
    config = yaml.safe_load(config_path.read_text())
    config["studies"]["grid"]["c_Ns_m2"] = [20000]
    config_path.write_text(yaml.safe_dump(config))
    process = snakemake(directory, "--profile", "profiles/default", "-n", "--quiet", "rules")
    output = process.stdout + process.stderr
    rules = {line.split()[0] for line in output.splitlines()
             if line.strip() and line.split()[0] in
             {"solve_chunk", "merge_chunks", "solve_profiles", "figures", "report", "all"}}
    assert rules == {"solve_chunk", "merge_chunks", "report", "all"}  # no figure reads grid
    counts = {line.split()[0]: int(line.split()[1]) for line in output.splitlines()
              if len(line.split()) == 2 and line.split()[1].isdigit()}
    assert counts["solve_chunk"] == 3  # the grid's 12 cases in chunks of 4


def _rules_to_run(directory: Path) -> set[str]:
    process = snakemake(directory, "--profile", "profiles/default", "-n", "--quiet", "rules")
    output = process.stdout + process.stderr
    return {line.split()[0] for line in output.splitlines()
            if len(line.split()) == 2 and line.split()[1].isdigit()} - {"total"}


@pytest.mark.parametrize("edit", ["fig2_bilinear", "irregularity", "template"])
def test_an_edit_outside_the_studies_reruns_no_study_chunk(small_run, tmp_path, edit):
    directory = tmp_path / "copy"
    shutil.copytree(small_run, directory, symlinks=True)
    config_path = directory / "config" / "config.yaml"
    config = yaml.safe_load(config_path.read_text())
    if edit == "fig2_bilinear":
        config["fig2_bilinear"] = {**SMALL_FIG2_BILINEAR, "travel_m": [40.0]}
        expected = {"experiment", "figures", "report", "all"}  # its figure reads it
    elif edit == "irregularity":
        config["irregularity"]["rms"]["speed_kmh"] = [60, 200]
        expected = {"study_table", "figures", "report", "all"}  # the RMS figures read it
    else:
        template = directory / "report" / "report.html.j2"
        template.write_text(template.read_text() + "\n")
        expected = {"report", "all"}
    config_path.write_text(yaml.safe_dump(config))
    assert _rules_to_run(directory) == expected


def test_a_renamed_fig2_study_bound_by_role_still_gives_fig2_and_its_claims(tmp_path):
    """A study of another name bound to fig2, and mass variants of the config's own names
    (no report code knows 'rails_and_sleepers'), end to end."""
    copy_workflow(tmp_path)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    # one damping: the convergence sweep of the peak cases takes half as long
    config["studies"] = {"paper_figure_two": {**SMALL_STUDIES["fig2"], "c_Ns_m2": [9033]}}
    config.pop("irregularity")
    config.pop("bridges")
    config["report"] = {"fig2": "paper_figure_two"}
    config["fig2_bilinear"] = SMALL_FIG2_BILINEAR
    config |= SMALL_EXPERIMENTS
    config["mass_variants_kg_m"] = {"rails_and_sleepers": 653.3, "rails_only": 120.0}
    text = yaml.safe_dump(config).replace("rails_and_sleepers", "heavy_sleepers")
    assert "rails_and_sleepers" not in text and "rails_only" in text
    (tmp_path / "config" / "config.yaml").write_text(text.replace("rails_only", "bare_rails"))
    snakemake(tmp_path)
    text = (tmp_path / "results" / "report" / "report.html").read_text()
    parser = _Images()
    parser.feed(text)
    # the only figures whose roles are all bound: Fig. 2, the cancellation map and the Fig. 2
    # cases on the bilinear track (they read the study bound to fig2)
    assert parser.figures == ["figure-fig2", "figure-cancellation", "figure-passage_approach"]
    assert "Fig. 2 peak at L_s = 0.75 m" in text
    assert "effect of imperfections on the longitudinal response is significant" in text
    assert "paper_figure_two" in text  # in the study table
    assert "on the bilinear track" in text  # the time-domain passages read the fig2 role
    assert "heavy_sleepers" in text and "bare_rails" in text
    assert "rails_and_sleepers" not in text and "rails_only" not in text


def test_a_role_bound_to_a_missing_study_fails_before_any_job(tmp_path):
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["report"] = {"fig2": "figure_two"}
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(config))
    process = snakemake(ROOT, "-n", "--configfile", str(path), check=False)
    output = process.stdout + process.stderr
    assert process.returncode != 0
    assert "report.fig2: no study named 'figure_two'" in output
    assert "Building DAG" not in output


def test_stale_and_truncated_chunks_are_solved_again_not_merged(tmp_path):
    """After .snakemake/ is removed and the config changed, or a chunk is truncated, the
    merge does not trust the old files: it fails naming them and why, and removes them, so
    that the next run solves each again in its own job."""
    copy_workflow(tmp_path)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    study = {"speed_kmh": [60, 120], "k_kN_m2": [6000], "c_Ns_m2": [9033],
             "Ls_m": [0.5, 1.0], "mass": ["rails_only"], "chunk_size": 2}
    config["studies"] = {"s": study}
    path = tmp_path / "config" / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    summary = tmp_path / "results" / "s" / "summary.parquet"
    snakemake(tmp_path, str(summary.relative_to(tmp_path)))
    first = pd.read_parquet(summary)
    shutil.rmtree(tmp_path / ".snakemake")
    config["studies"]["s"]["c_Ns_m2"] = [20000]
    path.write_text(yaml.safe_dump(config))
    summary.unlink()
    chunk = tmp_path / "results" / "s" / "chunks" / "1.parquet"
    chunk.write_bytes(chunk.read_bytes()[:100])
    failed = snakemake(tmp_path, str(summary.relative_to(tmp_path)), check=False)
    said = failed.stdout + failed.stderr
    assert failed.returncode != 0 and not summary.exists()
    assert "2 chunk file(s) cannot be merged, removed; run again" in said
    assert "chunk 0" in said and "config_sha256" in said
    assert "chunk 1" in said and "unreadable" in said
    assert not list((tmp_path / "results" / "s" / "chunks").glob("*.parquet"))
    again = snakemake(tmp_path, str(summary.relative_to(tmp_path)))
    assert again.stderr.count("rule solve_chunk:") == 2  # each chunk by its own job
    second = pd.read_parquet(summary)
    assert set(second["c"]) == {20000.0} and len(second) == 4
    assert not np.array_equal(first["u_total_max"], second["u_total_max"])


def test_the_report_refuses_a_summary_computed_from_another_config(small_run, tmp_path):
    """After .snakemake/ is removed and a study's config changed, Snakemake sees nothing stale
    (the outputs are newer than their inputs); the report, forced, must not read the old
    summary as the new config's: it fails naming the table and how to redo it, and writes no
    report."""
    directory = tmp_path / "copy"
    shutil.copytree(small_run, directory, symlinks=True)
    shutil.rmtree(directory / ".snakemake")
    report = directory / "results" / "report" / "report.html"
    report.unlink()
    config_path = directory / "config" / "config.yaml"
    config = yaml.safe_load(config_path.read_text())
    config["studies"]["grid"]["c_Ns_m2"] = [20000]
    config_path.write_text(yaml.safe_dump(config))
    process = snakemake(directory, "results/report/report.html", "--rerun-triggers", "mtime",
                        "--allowed-rules", "report", "--forcerun", "report", check=False)
    log = directory / "results" / "report" / "logs" / "report.log"
    output = process.stdout + process.stderr + (log.read_text() if log.exists() else "")
    assert process.returncode != 0
    assert "results/grid/summary.parquet is" in output and "computed again" in output
    assert not report.exists()


def test_strict_fails_the_run_through_snakemake_and_leaves_no_summary(tmp_path):
    """`strict: true`: a study with a case without a steady state fails its job, saying which
    status and case, and no summary is written that a rerun would trust."""
    copy_workflow(tmp_path)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"] = {"s": {"speed_kmh": [100, 20000], "k_kN_m2": [6000],
                               "c_Ns_m2": [9033], "Ls_m": [0.75], "mass": ["rails_only"]}}
    config["strict"] = True
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    process = snakemake(tmp_path, "results/s/summary.parquet", check=False)
    logs = "".join(path.read_text() for path in (tmp_path / "results").rglob("*.log"))
    output = process.stdout + process.stderr + logs
    assert process.returncode != 0
    assert "strict: true" in output and "supercritical" in output and "20000" in output
    assert not (tmp_path / "results" / "s" / "summary.parquet").exists()
    assert not list((tmp_path / "results" / "s").rglob("*.parquet"))


def test_the_rules_write_only_where_the_path_table_says():
    """Every path a rule writes (its outputs, logs and benchmarks) is a pattern of
    ``longtrack.studies.paths.PATHS``, written nowhere else, and every fixed folder of the table
    is a name no study may take."""
    import re

    from longtrack.studies.config import RESERVED_NAMES
    from longtrack.studies.paths import PATHS

    rules = "".join(path.read_text() for path in [ROOT / "Snakefile",
                                                   *sorted((ROOT / "workflow" / "rules")
                                                           .glob("*.smk"))])
    literals = re.findall(r'"(results/[^"]*)"', rules)
    assert literals == []
    folders = {pattern.split("/")[1] for pattern in PATHS.values()
               if not pattern.split("/")[1].startswith("{")}
    assert folders <= set(RESERVED_NAMES)


def test_the_import_scan_finds_what_a_parse_of_each_module_finds():
    """longtrack.workflow scans sources for their longtrack imports (Snakemake walks the graph
    at every start): for every module of the package and every script, the same modules as
    Python's own parser finds, in every import statement wherever it stands."""
    import ast

    from longtrack.workflow import _module_file, _parsed_imports

    files = [*sorted((ROOT / "src" / "longtrack").rglob("*.py")),
             *sorted((ROOT / "scripts").glob("*.py"))]
    for path in files:
        parsed = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                parsed |= {alias.name for alias in node.names
                           if alias.name.split(".")[0] == "longtrack"}
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("longtrack"):
                parsed |= {node.module, *(f"{node.module}.{alias.name}" for alias in node.names
                                          if _module_file(f"{node.module}.{alias.name}"))}
        assert _parsed_imports(str(path), path.stat().st_mtime_ns) == parsed, path
    assert len(files) > 80  # the package and its scripts, not an empty folder


def test_the_figures_depend_on_every_module_they_are_drawn_with(small_run):
    """Rule figures' library input (longtrack.workflow.script_modules of its script): every
    longtrack module the small run's figures job loaded (its log lists them) is in it, those
    imported only while a figure is drawn among them, so that editing any of them redraws the
    figures."""
    from longtrack.studies.paths import PATHS
    from longtrack.workflow import script_modules

    log = (small_run / PATHS["log_figures"]).read_text()
    loaded = set(json.loads(re.search(r"library modules loaded: (\[.*\])", log).group(1)))
    library = set(script_modules(ROOT / "scripts" / "figure.py"))
    assert str(ROOT / "src" / "longtrack" / "report" / "log_labels.py") in loaded  # lazily
    assert str(ROOT / "src" / "longtrack" / "report" / "plots.py") in loaded
    assert loaded <= library, loaded - library


@pytest.mark.parametrize("figure, axis, value", [
    ("fig2", "speed_kmh", 61.0), ("fig2_laws", "speed_kmh", 61.0),
    ("phased", "speed_kmh", 61.0), ("convergence", "speed_kmh", 61.0),
    ("dynamic_factor", "Ls", 0.61)])
def test_a_study_axis_a_figure_does_not_name_is_a_curve_of_its_own(small_run, figure, axis,
                                                                   value):
    """Each table a figure groups, with every row doubled at a second value of a study axis
    it holds one value of (its numbers ×1.01): every curve of the figure is drawn twice, once
    per value, its label saying which (grouped by the axes of core.parameters, not by a list
    of names that would merge the two into one curve)."""
    from longtrack.core.parameters import PARAMETERS
    from longtrack.report.figures import FIGURES, figure_tables
    from longtrack.workflow import figure_inputs, report_roles

    config = yaml.safe_load((small_run / "results" / "report" / "config_used.yaml").read_text())
    roles = report_roles(config)
    paths = {key: small_run / path for key, path in figure_inputs(figure, roles).items()}
    tables = figure_tables(figure, {key: pd.read_parquet(path) for key, path in paths.items()})

    def labels(tables):
        drawn, _ = FIGURES[figure].draw(tables, FIGURES[figure].params(config))
        return [label for axes in drawn.axes for label in axes.get_legend_handles_labels()[1]]

    def doubled(table):
        if axis not in table.columns or table[axis].nunique() != 1 or "u_total_max" not in table:
            return table
        other = table.copy()
        other[axis] = value
        numbers = [column for column in other.columns if column.startswith(("u_", "N_"))]
        other[numbers] = other[numbers] * 1.01
        return pd.concat([table, other], ignore_index=True)

    before = labels(tables)
    first = float(next(t[axis].iloc[0] for t in tables.values() if axis in t.columns))
    after = labels({key: doubled(table) for key, table in tables.items()})
    unit = {"speed_kmh": "km/h", "Ls": "m"}[axis]
    # The curves of the doubled tables: their labels are replaced by one per value.
    replaced = [label for label in before if label not in after]
    assert [label for label in replaced if "c = " in label or "k = " in label], before
    for label in replaced:
        for shown in (first, value):
            assert f"{label}, {PARAMETERS[axis].label} = {shown:g} {unit}" in after, (
                label, shown, after)
    assert len(after) == len(before) + len(replaced)


def test_a_kinds_table_depends_on_every_module_it_runs_and_not_on_the_other_kinds():
    """Rule study_table's library input for each kind (longtrack.workflow.kind_script_modules):
    every longtrack module whose code runs while the kind's table is made (recorded by
    cProfile) is in it, and the other kind's modules are not, so that editing the bridges'
    model reruns no RMS table and editing the RMS code no bridges table."""
    import cProfile
    import pstats

    from longtrack.studies.kinds import STUDY_KINDS, prepare_config
    from longtrack.workflow import kind_script_modules

    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["irregularity"] = {"rms": {**SMALL_IRREGULARITY["rms"], "speed_kmh": [160],
                                      "band": ["short"], "spectrum": ["fra_5"]}}
    config["bridges"] = {"track_bridge": {"deck_length_m": [30], "spacing_m": 2.0}}
    prepare_config(config, ROOT / "config" / "schema.yaml")
    inputs = {}
    for kind, name in (("irregularity", "rms"), ("bridges", "track_bridge")):
        profile = cProfile.Profile()
        profile.enable()
        STUDY_KINDS[kind].table(STUDY_KINDS[kind].settings(config, name))
        profile.disable()
        ran = {file for file, _, _ in pstats.Stats(profile).stats if "/longtrack/" in file}
        inputs[kind] = set(kind_script_modules(ROOT / "scripts" / "study_table.py", kind))
        assert ran and ran <= inputs[kind], ran - inputs[kind]
    source = ROOT / "src" / "longtrack"
    assert str(source / "core" / "bridge.py") in inputs["bridges"] - inputs["irregularity"]
    assert str(source / "irregularity" / "rms.py") in inputs["irregularity"] - inputs["bridges"]
    assert str(source / "studies" / "tables.py") in inputs["irregularity"] & inputs["bridges"]


def test_a_bridges_study_of_several_chunks_is_their_merge_bit_for_bit(tmp_path):
    """#34: a bridges study in chunks (chunk_size 1: two bridges, two jobs) is made by a job
    per chunk and merged: the table is the one the whole grid gives in one go, bit for bit,
    with the chunks in its metadata; a chunk made under another config is refused by the
    merge, removed, and named."""
    import pyarrow.parquet as pq

    from longtrack.studies.kinds import STUDY_KINDS, prepare_config
    from longtrack.studies.tables import StaleChunks, kind_chunk_identity, merge_kind_chunks

    copy_workflow(tmp_path)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["bridges"] = {"chunked": {"deck_length_m": [30, 60], "bearing_stiffness_N_m": [3e8],
                                     "spacing_m": 1.0, "chunk_size": 1}}
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    process = snakemake(tmp_path, "results/bridges/chunked.parquet")
    assert process.stderr.count("rule kind_chunk:") == 2
    merged = tmp_path / "results" / "bridges" / "chunked.parquet"
    metadata = pq.read_schema(merged).metadata
    assert json.loads(metadata[b"longtrack.chunks"]) == 2
    prepare_config(config, ROOT / "config" / "schema.yaml")
    kind = STUDY_KINDS["bridges"]
    settings = kind.settings(config, "chunked")
    pd.testing.assert_frame_equal(pd.read_parquet(merged), kind.table(settings),
                                  check_exact=True)
    chunks = sorted((tmp_path / "results" / "bridges" / "chunked" / "chunks").glob("*.parquet"))
    assert [path.name for path in chunks] == ["0.parquet", "1.parquet"]
    other = [kind_chunk_identity("bridges", "chunked", "another config", index, index,
                                 index + 1) for index in range(2)]
    with pytest.raises(StaleChunks, match="chunk 0 .* made for config_sha256"):
        merge_kind_chunks(other, chunks, kind.units(settings), tmp_path / "again.parquet")
    assert not any(path.exists() for path in chunks)
    assert not (tmp_path / "again.parquet").exists()
