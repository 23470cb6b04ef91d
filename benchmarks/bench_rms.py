"""Cost of one RMS case under random irregularity, against one phased closed-form case, in one
run.

    python benchmarks/bench_rms.py

One RMS case is one speed, one spectrum, one band and one track (the Fig. 2 track, c = 9033
N·s/m², EMU-250 train): its wavenumber quadrature, doubled until the RMS maxima settle to 1e-3,
and the search over the train.  The baseline is one case of the batched phased closed form (the
same load, one imperfection length), measured in the same run; the ratio says how many such
cases one RMS case costs.  Also the report's default RMS study (every spectrum at once).
Writes benchmarks/results/rms.json.
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")  # one core

import numpy as np  # noqa: E402
from common import best_of, paper_range_cases, write_results  # noqa: E402

from longtrack import LOADS, PAPER_TRACK, PAPER_TRAIN, summarise_cases  # noqa: E402
from longtrack.core.cases import Cases  # noqa: E402
from longtrack.core.model import varying_load_amplitude  # noqa: E402
from longtrack.irregularity.rms import rms_response  # noqa: E402
from longtrack.irregularity.spectra import SPECTRA, band

GOAL_SECONDS = 1.0
PER_PROFILE = float(varying_load_amplitude(0.2, 1.0, 1.2e9))


def main() -> None:
    figures = {"goal_s_per_rms_case": GOAL_SECONDS, "cases": {}}
    print(f"{'load':<20}{'band':<7}{'km/h':>6}{'s/RMS case':>12}{'nodes':>8}"
          f"{'× one phased case':>20}")
    for load_name in ("axles_phased", "distributed_phased"):
        load = LOADS[load_name].build(PAPER_TRAIN.length, None)
        batch = paper_range_cases(5000, seed=4)
        batch = Cases(**{**{f: getattr(batch, f) for f in batch.__dataclass_fields__},
                         "imperfection_wavenumber": batch.omega / batch.speed})
        batch_time, _ = best_of(3, lambda load=load, batch=batch: summarise_cases(
            batch, load=load))
        single = batch_time / len(batch)
        figures[f"{load_name}_closed_s_per_case"] = single
        for band_name in ("D1", "D2", "short"):
            for speed_kmh in (60.0, 300.0):
                case = Cases.from_model(PAPER_TRACK, PAPER_TRAIN, speed_kmh / 3.6)
                elapsed, result = best_of(2, lambda case=case, load=load, b=band_name:
                                           rms_response(case, load, [SPECTRA["german_low"]],
                                                        band(b, (0.3, 3.0)), PER_PROFILE))
                key = f"{load_name}/{band_name}/{speed_kmh:g}"
                figures["cases"][key] = {"s": elapsed, "nodes": result.nodes,
                                         "status": result.status,
                                         "ratio_to_closed_case": elapsed / single}
                print(f"{load_name:<20}{band_name:<7}{speed_kmh:>6.0f}{elapsed:>12.3f}"
                      f"{result.nodes:>8}{elapsed / single:>20,.0f}")
    times = [entry["s"] for entry in figures["cases"].values()]
    axles = [entry["s"] for key, entry in figures["cases"].items()
             if key.startswith("axles_phased")]
    figures["max_s_per_rms_case"] = max(times)
    figures["max_s_per_rms_case_axles_phased"] = max(axles)
    # The report's default study: 9 speeds × 3 bands, 8 spectra in one quadrature each.
    load = LOADS["axles_phased"].build(PAPER_TRAIN.length, None)
    start = time.perf_counter()
    for speed_kmh in np.arange(60.0, 301.0, 30.0):
        for band_name in ("D1", "D2", "short"):
            rms_response(Cases.from_model(PAPER_TRACK, PAPER_TRAIN, speed_kmh / 3.6), load,
                         list(SPECTRA.values()), band(band_name, (0.3, 3.0)), PER_PROFILE)
    figures["default_study_s"] = time.perf_counter() - start
    path = write_results("rms", figures)
    print(f"slowest RMS case {max(times):.2f} s (axles_phased {max(axles):.2f} s; goal "
          f"{GOAL_SECONDS:g} s); default RMS study (27 cases × 8 spectra) "
          f"{figures['default_study_s']:.1f} s")
    print(f"written to {path}")


if __name__ == "__main__":
    main()
