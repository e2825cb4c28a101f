"""Navigation parameters, named as PX4's: the return altitude, the cruise speed of guided
moves (DO_REPOSITION, RTL) and the acceptance radius that ends them."""

from __future__ import annotations

from .params import REAL32, ParamSpec

__all__ = ["nav_specs"]


def nav_specs() -> list[ParamSpec]:
    """RTL_RETURN_ALT, MPC_XY_CRUISE, NAV_ACC_RAD."""
    return [
        ParamSpec(
            "RTL_RETURN_ALT",
            REAL32,
            10.0,  # PX4: 60 m; this vehicle flies test patterns close to home
            0.0,
            150.0,
            "m",
            "RTL climbs to at least this height above home before it returns",
        ),
        ParamSpec(
            "MPC_XY_CRUISE",
            REAL32,
            2.0,  # PX4: 5 m/s
            0.5,
            5.0,
            "m/s",
            "speed of guided moves (DO_REPOSITION, RTL's return) unless a command sets one",
        ),
        ParamSpec(
            "NAV_ACC_RAD",
            REAL32,
            0.3,  # PX4: 10 m (waypoints); here the point where RTL starts to land
            0.05,
            10.0,
            "m",
            "acceptance radius: a guided move has arrived this close to its target",
        ),
    ]
