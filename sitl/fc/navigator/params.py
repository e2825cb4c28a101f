"""Navigation parameters, named as PX4's: the takeoff height and the climb and descent rates,
read live; the return altitude, the cruise speed of guided moves (DO_REPOSITION, RTL), the
acceptance radius that ends them, POSCTL's sticks and manual-control loss, set disarmed."""

from __future__ import annotations

from ..params import INT32, REAL32, Applies, ParamSpec

__all__ = ["RCL_HOLD", "RCL_LAND", "RCL_RETURN", "nav_specs", "takeoff_specs"]

RCL_HOLD, RCL_RETURN, RCL_LAND = 1, 2, 3  # NAV_RCL_ACT, PX4's values
_LIVE = Applies.LIVE


def takeoff_specs() -> list[ParamSpec]:
    """MIS_TAKEOFF_ALT, MPC_TKO_SPEED and MPC_LAND_SPEED, read where used: live in flight."""
    return [
        ParamSpec(
            "MIS_TAKEOFF_ALT",
            REAL32,
            2.5,
            0.5,
            50.0,
            "m",
            "takeoff height above home",
            applies=_LIVE,
        ),
        ParamSpec(
            "MPC_TKO_SPEED", REAL32, 1.0, 0.2, 3.0, "m/s", "takeoff climb rate", applies=_LIVE
        ),
        ParamSpec(
            "MPC_LAND_SPEED", REAL32, 0.7, 0.2, 2.0, "m/s", "landing descent rate", applies=_LIVE
        ),
    ]


def nav_specs() -> list[ParamSpec]:
    """RTL_RETURN_ALT, MPC_XY_CRUISE, NAV_ACC_RAD, the stick scales and manual-control loss."""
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
        ParamSpec("MPC_VEL_MANUAL", REAL32, 2.0, 0.5, 5.0, "m/s", "POSCTL full-stick speed"),
        ParamSpec("MPC_Z_VEL_MAX_UP", REAL32, 1.0, 0.2, 3.0, "m/s", "POSCTL full-stick climb"),
        ParamSpec("MPC_Z_VEL_MAX_DN", REAL32, 0.7, 0.2, 2.0, "m/s", "POSCTL full-stick descent"),
        ParamSpec("MPC_MAN_Y_MAX", REAL32, 60.0, 5.0, 180.0, "deg/s", "POSCTL full-stick yaw rate"),
        ParamSpec("MPC_HOLD_DZ", REAL32, 0.1, 0.0, 0.5, "", "stick deadzone around centre"),
        ParamSpec(
            "COM_RC_LOSS_T", REAL32, 0.5, 0.1, 35.0, "s", "manual control loss timeout (wall time)"
        ),
        ParamSpec(
            "NAV_RCL_ACT",
            INT32,
            RCL_RETURN,
            RCL_HOLD,
            RCL_LAND,
            "",
            "manual control loss action (PX4's): 1 hold, 2 return (RTL), 3 land",
        ),
    ]
