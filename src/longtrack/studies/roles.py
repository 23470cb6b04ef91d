"""The roles a study plays in the report, and how a config binds studies to them.

The report's parts (figures, tables, claims) ask for studies by role, never by study name.  A
config's top-level ``report: {<role>: <study name>}`` binds them; a role it does not name is
bound to the study of the same name, if there is one.  A part is drawn when every role it needs
is bound.
"""

from __future__ import annotations

__all__ = ["ROLES", "bind_roles", "bind_study_roles"]

#: Role → what the report expects of the study bound to it.
ROLES: dict[str, str] = {
    "fig1": "the paper's Fig. 1 case: one case, with profiles",
    "fig2": "the paper's Fig. 2: max|u| over L_s at one speed and k, per c and mass variant",
    "fig2_paper_method": "the Fig. 2 cases by the paper's Fourier method (fixed λ and n)",
    "critical_speed": "the undamped constant-load response from 0 km/h up (dynamic factors)",
    "fig2_bounds": "the Fig. 2 conditions over ranges of c, k and m (where the peak goes)",
    "map": "a grid over speed and L_s (maps)",
    "axles": "the Fig. 2 cases with axle loads (against the uniform load)",
    "axles_phased": "the Fig. 2 cases with axle loads, each axle at its own phase",
    "distributed_phased": "the Fig. 2 cases with the uniform load, each point at its own phase",
    "loaded_unloaded": "the Fig. 2 cases on the code's loaded/unloaded track (UIC 774-3)",
    "bilinear": "Fig. 2 cases on the code's bilinear track (nonlinear solver), against the same "
                "cases on the linear track",
    "fig2_wheel_track": "the Fig. 2 cases under the wheel–track law of the varying load",
    "map_wheel_track": "a grid over speed and L_s under the wheel–track law (where the varying "
                       "part is significant)",
    "fig2_two_layer": "the Fig. 2 cases on the track as two layers (foundation two_layer), "
                      "against the one-layer fig2",
    "map_two_layer": "a grid over speed and L_s on the two-layer track, its points among the "
                     "map's (the one-layer model's error)",
    "kf_map_two_layer": "the Fig. 2 conditions on the two-layer track over the fastenings' "
                        "stiffness, its L_s among fig2's",
}


def bind_study_roles(config: dict, key: str, roles) -> dict[str, str]:
    """Role → study name of config section *key* for every bound role of *roles* (a role the
    config's ``report:`` names, or one a study of *key* is named after).

    Raises
    ------
    ValueError
        ``report.<role>`` names a study *key* does not have.
    """
    studies = config.get(key) or {}
    explicit = config.get("report") or {}
    for role in roles:
        if role in explicit and explicit[role] not in studies:
            raise ValueError(f"report.{role}: no study named {explicit[role]!r}; "
                             f"{key}: {', '.join(studies) or 'none'}")
    return {role: explicit.get(role, role) for role in roles
            if role in explicit or role in studies}


def bind_roles(config: dict) -> dict[str, str]:
    """Role → parameter study (``studies:``) for every bound role of :data:`ROLES`
    (:func:`bind_study_roles`)."""
    return bind_study_roles(config, "studies", ROLES)
