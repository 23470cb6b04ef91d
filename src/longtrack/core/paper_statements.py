"""What the paper states, in one place: the values the report and the experiments compare
against or reuse (Czyczuła & Chudyba 2018, section numbers given).  The model's own section 5
values (track, train, imperfection, mass variants) are :mod:`longtrack.core.model`'s, the
code's 2 mm and 20/60 kN/m :mod:`longtrack.core.resistance`'s."""

from __future__ import annotations

__all__ = ["PAPER_CRITICAL_RANGE_KMH", "PAPER_PEAK_LS", "PAPER_NEGLIGIBLE_UP_TO_KMH",
           "PAPER_RESPONSE_EXTENT_M", "PAPER_DAMPING_RANGE", "PAPER_DAMPING", "PAPER_SPEED_KMH",
           "PAPER_STIFFNESS", "PAPER_PERIOD_M", "PAPER_MODES"]

#: The critical speed is 4000–7000 km/h (section 3) [km/h].
PAPER_CRITICAL_RANGE_KMH = (4000.0, 7000.0)
#: The Fig. 2 peak is at L_s = 0.75 m (section 5) [m].
PAPER_PEAK_LS = 0.75
#: The dynamic factor is negligible up to 300 km/h (section 3) [km/h].
PAPER_NEGLIGIBLE_UP_TO_KMH = 300.0
#: The response is confined to about 300 m either side of the train (section 5) [m].
PAPER_RESPONSE_EXTENT_M = 300.0
#: The damping lies in c = 9033–75000 N·s/m² (section 5) [N·s/m²].
PAPER_DAMPING_RANGE = (9033.0, 75000.0)
#: The lighter damping, the one the Fig. 2 peaks and the code's load cases use [N·s/m²].
PAPER_DAMPING = PAPER_DAMPING_RANGE[0]
#: The speed of the Fig. 2 example (section 5) [km/h].
PAPER_SPEED_KMH = 60.0
#: The foundation stiffness k = 6000 kN/m² of the example (section 5) [N/m²].
PAPER_STIFFNESS = 6.0e6
#: The Fourier period λ = 780 m of the paper's series (section 5) [m]
#: (:data:`longtrack.solvers.base.PAPER_DISCRETISATION`).
PAPER_PERIOD_M = 780.0
#: The number of modes n = 1000 of the paper's series (section 5).
PAPER_MODES = 1000
