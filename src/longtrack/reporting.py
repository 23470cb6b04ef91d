"""What the report says, computed: critical-speed tables, dynamic factors, the study table and
the paper-versus-reproduction claims, each with the inputs used and a verdict."""

from __future__ import annotations

import hashlib
import importlib.metadata
import json
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd

from .figures import dynamic_factors, paper_method_deviation, peak_locations
from .model import critical_speed
from .study import solve_row

__all__ = ["critical_speed_table", "dynamic_factor_table", "study_table", "failed_cases",
           "peak_crossings", "peak_outcome", "paper_method_error", "FIGURE_CAPTIONS",
           "fig2_peaks",
           "response_extent", "claims", "provenance", "PACKAGES"]

KMH = 3.6
PAPER_CRITICAL_RANGE_KMH = (4000.0, 7000.0)
PAPER_PEAK_LS = 0.75
PACKAGES = ("longtrack", "numpy", "scipy", "pandas", "pyarrow", "snakemake", "jinja2",
            "matplotlib", "weasyprint", "pyyaml", "jsonschema")


def critical_speed_table(config: dict) -> pd.DataFrame:
    """v_cr = √(EA/m) (eq. 7) for each mass variant, beside the paper's 4000–7000 km/h."""
    ea = config["track"]["E_Pa"] * config["track"]["A_m2"]
    rows = []
    for name, mass in config["mass_variants_kg_m"].items():
        v = float(critical_speed(ea, mass))
        low, high = PAPER_CRITICAL_RANGE_KMH
        rows.append({"mass variant": name, "m [kg/m]": mass, "v_cr [m/s]": v,
                     "v_cr [km/h]": v * KMH,
                     "within the paper's 4000–7000 km/h": "yes" if low <= v * KMH <= high
                     else "no"})
    return pd.DataFrame(rows)


def dynamic_factor_table(summary: pd.DataFrame, speed_kmh: float = 300.0) -> pd.DataFrame:
    """Dynamic factors of the constant-load response at *speed_kmh*, per mass variant and k."""
    factors = dynamic_factors(summary)
    at = factors[np.isclose(factors["speed_kmh"], speed_kmh)]
    return pd.DataFrame({
        "mass variant": at["mass_variant"], "k [MN/m²]": at["k"] / 1e6,
        f"displacement factor at {speed_kmh:.0f} km/h": at["displacement_factor"],
        f"rail-force factor at {speed_kmh:.0f} km/h": at["force_factor"],
    }).reset_index(drop=True)


def study_table(summaries: dict[str, pd.DataFrame], seconds: dict[str, float]) -> pd.DataFrame:
    """One row per study: cases, solver, a count per status, solve time."""
    statuses = sorted({status for frame in summaries.values() for status in frame["status"]},
                      key=lambda status: (status != "ok", status))
    rows = []
    for name, frame in summaries.items():
        counts = frame["status"].value_counts()
        rows.append({"study": name, "cases": len(frame),
                     "solver": ", ".join(sorted(frame["solver"].unique())),
                     **{status: int(counts.get(status, 0)) for status in statuses},
                     "solve time [s]": seconds.get(name, float("nan"))})
    return pd.DataFrame(rows)


def failed_cases(summaries: dict[str, pd.DataFrame], limit: int = 20) -> pd.DataFrame:
    """The first *limit* cases per study whose status is not 'ok', with their inputs."""
    parts = []
    for name, frame in summaries.items():
        bad = frame[frame["status"] != "ok"].head(limit)
        if len(bad):
            parts.append(pd.DataFrame({
                "study": name, "status": bad["status"], "speed [km/h]": bad["speed_kmh"],
                "k [kN/m²]": bad["k"] / 1e3, "c [N·s/m²]": bad["c"], "L_s [m]": bad["Ls"],
                "m [kg/m]": bad["m"]}))
    columns = ["study", "status", "speed [km/h]", "k [kN/m²]", "c [N·s/m²]", "L_s [m]",
               "m [kg/m]"]
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=columns)


def fig2_peaks(summary: pd.DataFrame) -> pd.DataFrame:
    """Peak of max|u| over L_s for each (mass variant, c), refined by a parabola; the peak L_s
    is NaN where max|u| is largest at an end of the L_s range (no peak inside it)."""
    peaks = peak_locations(summary)
    static = summary.groupby(["mass_variant", "c"])["u_static_max"].first()
    rows = []
    for row in peaks.itertuples():
        constant = float(static[(row.mass_variant, row.c)])
        rows.append({"mass variant": row.mass_variant, "c [N·s/m²]": row.c,
                     "peak L_s [m]": row.peak_Ls, "peak max|u| [mm]": row.peak_u * 1e3,
                     "constant part max|u₀| [mm]": constant * 1e3,
                     "peak / constant part": row.peak_u / constant})
    return pd.DataFrame(rows)


def paper_method_error(fig2: pd.DataFrame, paper_method: pd.DataFrame) -> float:
    """Largest relative error of the paper-method (λ = 780 m, n = 1000) Fig. 2 curves."""
    return float(paper_method_deviation(fig2, paper_method)["deviation"].max())


def peak_crossings(summary: pd.DataFrame, target: float = PAPER_PEAK_LS) -> pd.DataFrame:
    """For each (mass variant, k), the damping c [N·s/m²] at which the Fig. 2 peak sits at
    L_s = *target* (linear interpolation between neighbouring c), if any."""
    rows = []
    for (variant, stiffness), group in peak_locations(summary).groupby(["mass_variant", "k"]):
        group = group.sort_values("c").dropna(subset=["peak_Ls"])
        c, ls = group["c"].to_numpy(), group["peak_Ls"].to_numpy() - target
        crossings = [c[i] - ls[i] * (c[i + 1] - c[i]) / (ls[i + 1] - ls[i])
                     for i in range(len(c) - 1) if ls[i] * ls[i + 1] <= 0 and ls[i] != ls[i + 1]]
        rows.append({"mass variant": variant, "k [kN/m²]": stiffness / 1e3,
                     "c range with a peak [N·s/m²]":
                         f"{c.min():.0f}–{c.max():.0f}" if len(c) else "none",
                     "peak L_s over that range [m]":
                         f"{ls.min() + target:.3f}–{ls.max() + target:.3f}" if len(c) else "–",
                     "c putting the peak at 0.75 m [N·s/m²]":
                         ", ".join(f"{x:.0f}" for x in crossings) or "none"})
    return pd.DataFrame(rows)


def peak_outcome(crossings: pd.DataFrame) -> str:
    """One plain sentence: which combinations put the Fig. 2 peak at 0.75 m, if any."""
    key = "c putting the peak at 0.75 m [N·s/m²]"
    hits = crossings[crossings[key] != "none"]
    misses = sorted({row["mass variant"].replace("_", " ") for _, row in crossings.iterrows()}
                    - {row["mass variant"].replace("_", " ") for _, row in hits.iterrows()})
    if hits.empty:
        return "No combination of damping, stiffness and mass within the paper's ranges puts " \
               "the peak at 0.75 m."
    sentences = [f"With {row['mass variant'].replace('_', ' ')} and k = "
                 f"{row['k [kN/m²]']:.0f} kN/m², the peak is at 0.75 m for c ≈ {row[key]} N·s/m²."
                 for _, row in hits.iterrows()]
    if misses:
        sentences.append(f"With {' or '.join(misses)} it never is, whatever c in the paper's "
                         "range.")
    sentences.append("The paper's value is therefore reachable only for the combinations "
                     "named, none of which the paper states.")
    return " ".join(sentences)


def response_extent(row, fraction: float = 0.01, part: str = "total") -> float:
    """Distance [m] beyond the train's ends within which the response exceeds *fraction* of its
    peak (the larger of the two sides), from the closed form out to 5 km."""
    xi = np.linspace(-5000.0, 5000.0, 100001)
    solution = solve_row(row, xi=xi)
    magnitude = (np.abs(solution.u_static) if part == "static"
                 else np.abs(solution.u_static) + np.abs(solution.u_dynamic))
    above = np.flatnonzero(magnitude >= fraction * magnitude.max())
    return float(max(xi[above[-1]], -xi[above[0]]) - row["train_length"] / 2)


def claims(config: dict, summaries: dict[str, pd.DataFrame]) -> list[dict]:
    """Each quantitative claim of the paper: inputs, our value, verdict, why."""
    out = []
    table = critical_speed_table(config)
    speeds = ", ".join(f"{r['v_cr [km/h]']:.0f} km/h (m = {r['m [kg/m]']:g} kg/m)"
                       for _, r in table.iterrows())
    ea = config["track"]["E_Pa"] * config["track"]["A_m2"]
    masses = [ea / (v / KMH) ** 2 for v in PAPER_CRITICAL_RANGE_KMH[::-1]]
    inside = (table["within the paper's 4000–7000 km/h"] == "yes").any()
    out.append({
        "claim": "critical speed 4000–7000 km/h (section 3, eq. 7)",
        "inputs": f"EA = {ea:.4g} N, both mass variants",
        "ours": speeds,
        "verdict": "agree" if inside else "disagree",
        "why": "v_cr = √(EA/m) with the paper's own EA and m lies above the stated range; the "
               f"range needs m = {masses[0]:.0f}–{masses[1]:.0f} kg/m",
    })
    if "critical_speed" in summaries:
        factors = dynamic_factor_table(summaries["critical_speed"])
        worst_u = float(factors.iloc[:, 2].max() - 1)
        worst_n = float(factors.iloc[:, 3].max() - 1)
        out.append({
            "claim": "dynamic factor of the constant load negligible up to 300 km/h "
                     "(undamped track)",
            "inputs": "c = 0, k = 4000 and 6000 kN/m², both masses, v = 0–300 km/h",
            "ours": f"displacement +{worst_u * 100:.3f} %, rail force +{worst_n * 100:.3f} % "
                    "at 300 km/h",
            "verdict": "agree" if max(worst_u, worst_n) < 0.01 else "disagree",
            "why": "D = EA − m v² changes by m v²/EA ≈ 0.14 % at 300 km/h",
        })
    if "fig1" in summaries:
        row = summaries["fig1"].iloc[0]
        static = response_extent(row, part="static")
        extents = {f"Fig. 1 case, c = {row['c']:.0f}": response_extent(row),
                   "Fig. 1 case, c = 75000": response_extent({**row.to_dict(), "c": 75000.0})}
        if "fig2" in summaries:  # the Fig. 2 conditions at the paper's reported peak
            fig2 = summaries["fig2"]
            at_peak = fig2[np.isclose(fig2["Ls"], PAPER_PEAK_LS)
                           & (fig2["mass_variant"] == fig2["mass_variant"].iloc[0])]
            for _, case in at_peak.iterrows():
                extents[f"Fig. 2 case, L_s = 0.75 m, c = {case['c']:.0f}"] = \
                    response_extent(case)
        out.append({
            "claim": "response confined to about 300 m ahead of and behind the train "
                     "(section 5, basis of λ = 780 m)",
            "inputs": f"Fig. 1 case (v = {row['speed_kmh']:.0f} km/h, L_s = {row['Ls']} m) and "
                      "Fig. 2 case (v = 60 km/h), 1 % of the peak",
            "ours": f"constant part {static:.0f} m; total: "
                    + "; ".join(f"{name}: {value:.0f} m" for name, value in extents.items()),
            "verdict": "agree" if max(static, *extents.values()) <= 330 else "disagree",
            "why": "the constant part decays over 1/β ≈ 23 m; above cut-off the varying load "
                   "radiates waves that light damping lets travel much further",
        })
    if "fig2" in summaries:
        peaks = fig2_peaks(summaries["fig2"])
        near = (peaks["peak L_s [m]"] - PAPER_PEAK_LS).abs() <= 0.02
        listing = "; ".join(
            f"{r['mass variant'].replace('_', ' ')}, c = {r['c [N·s/m²]']:.0f}: "
            + (f"{r['peak L_s [m]']:.3f} m" if np.isfinite(r["peak L_s [m]"])
               else "no peak inside 0.3–1.2 m") for _, r in peaks.iterrows())
        crossings = (peak_crossings(summaries["fig2_bounds"])
                     if "fig2_bounds" in summaries else None)
        possible = ([] if crossings is None else
                    [f"{r['mass variant'].replace('_', ' ')}, k = {r['k [kN/m²]']:.0f} kN/m²: "
                     f"c ≈ {r['c putting the peak at 0.75 m [N·s/m²]']} N·s/m²"
                     for _, r in crossings.iterrows()
                     if r["c putting the peak at 0.75 m [N·s/m²]"] != "none"])
        verdict = "agree" if near.any() else "undetermined" if possible else "disagree"
        why = ("the peak sits near the resonance L_s ≈ 2πv/ω₀ (1.09 m for 653.3 kg/m, 0.47 m "
               "for 120 kg/m) and moves to longer L_s with damping; ")
        why += ("within the paper's ranges only " + "; ".join(possible)
                + " put it at 0.75 m, and the paper does not state c or m"
                if possible else "no combination within the paper's ranges puts it at 0.75 m")
        out.append({
            "claim": "Fig. 2 peak at L_s = 0.75 m (v = 60 km/h, k = 6000 kN/m²)",
            "inputs": "c = 9033 and 75000 N·s/m², both mass variants; c over 9033–75000 and "
                      "k = 4000, 6000 kN/m² for the bounds",
            "ours": listing,
            "verdict": verdict,
            "why": why,
        })
        significant = peaks["peak / constant part"].max()
        out.append({
            "claim": "effect of imperfections on the longitudinal response is significant",
            "inputs": "Fig. 2 cases, s₀ = 10 µm",
            "ours": f"peak max|u| up to {significant:.2f}× the constant-load max|u₀|",
            "verdict": "agree" if significant > 1.1 else "disagree",
            "why": "near resonance the varying part is as large as the constant part or larger",
        })
    return out


def _git(*args) -> str:
    try:
        return subprocess.run(["git", *args], capture_output=True, text=True, check=True,
                              cwd=Path(__file__).parent).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def provenance(config: dict) -> dict:
    """Config hash, git commit (and whether the tree had changes), package versions."""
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
            "git_dirty": dirty, "packages": versions}


def _data_uri(path: Path) -> str:
    import base64
    return "data:image/svg+xml;base64," + base64.b64encode(Path(path).read_bytes()).decode()


FIGURE_CAPTIONS = {
    "fig1": "Fig. 1 reproduced: distribution of the longitudinal rail displacement, "
            "v = 200 km/h, k = 6000 kN/m², with the paper's detail panel 350–400 m. The paper "
            "does not state c and L_s for this figure; the values used are printed on it.",
    "fig2": "Fig. 2 reproduced: maximum rail displacement against imperfection length, "
            "v = 60 km/h, k = 6000 kN/m², one curve per damping and mass variant, each peak "
            "marked. Dashed: the paper's Fourier method with its λ = 780 m, n = 1000.",
    "peak_bounds": "Where the Fig. 2 peak lies, and how high it is, over the paper's damping "
                   "range 9033–75000 N·s/m², both mass variants and k = 4000 and 6000 kN/m². "
                   "A line ends where max|u| no longer has a peak inside L_s = 0.3–1.2 m.",
    "convergence": "Error of the paper's discretisation against the exact closed form at the "
                   "Fig. 2 conditions, L_s = 0.75 m: (a) against the period λ at the paper's "
                   "mode density, (b) against the number of modes at λ = 780 m (dotted: the "
                   "paper's choice; dashed: longtrack's own a-posteriori error estimate), "
                   "(c) the resulting error along the paper's Fig. 2 curves.",
    "dynamic_factor": "Dynamic factor of the constant-load response (undamped track): the "
                      "increase of max|u₀| and max|N₀| over their static values.",
    "map_displacement": "Maximum rail displacement over train speed and imperfection length, "
                        "with the resonance line L_s = 2πv/ω₀ and the curve v = v*(ω), "
                        "ω = 2πv/L_s (they coincide at these speeds, v ≪ v_cr).",
    "map_force": "Maximum rail force over train speed and imperfection length, with the same "
                 "lines.",
    "loads": "The load spread uniformly over the train (the paper's model) against 28 equal "
             "axle loads with the same total (assumed EMU-250 layout: 7 cars, bogie pivots "
             "19.0 m apart, wheelbase 2.7 m).",
}


def render_report(*, config: dict, summaries: dict[str, pd.DataFrame],
                  seconds: dict[str, float], figures: dict[str, Path], template: Path,
                  css: Path, html_path: Path, pdf_path: Path, built: str) -> None:
    """Render the HTML report from *template* and the same HTML to PDF with WeasyPrint; both
    written to temporary names and renamed, so a failed run leaves no half-written report."""
    import os

    import jinja2
    import weasyprint
    import yaml

    context = {
        "config_yaml": yaml.safe_dump(config, sort_keys=False, allow_unicode=True,
                                      default_flow_style=None, width=95),
        "provenance": provenance(config),
        "built": built,
        "critical": critical_speed_table(config),
        "dynamic": (dynamic_factor_table(summaries["critical_speed"])
                    if "critical_speed" in summaries else None),
        "peaks": fig2_peaks(summaries["fig2"]) if "fig2" in summaries else None,
        "crossings": (peak_crossings(summaries["fig2_bounds"])
                      if "fig2_bounds" in summaries else None),
        "paper_error": (paper_method_error(summaries["fig2"], summaries["fig2_paper_method"])
                        if {"fig2", "fig2_paper_method"} <= summaries.keys() else None),
        "outcome": (peak_outcome(peak_crossings(summaries["fig2_bounds"]))
                    if "fig2_bounds" in summaries else None),
        "studies": study_table(summaries, seconds),
        "failed": failed_cases(summaries),
        "claims": claims(config, summaries),
        "figures": {name: {"name": name, "src": _data_uri(path),
                           "caption": FIGURE_CAPTIONS.get(name, name)}
                    for name, path in figures.items()},
        "total_seconds": sum(seconds.values()),
        "css": Path(css).read_text(),
    }
    environment = jinja2.Environment(loader=jinja2.FileSystemLoader(Path(template).parent),
                                     autoescape=True, undefined=jinja2.StrictUndefined)
    html = environment.get_template(Path(template).name).render(**context)
    for path in (html_path, pdf_path):
        Path(path).parent.mkdir(parents=True, exist_ok=True)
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
