"""The commander's failsafe parameters, named as PX4's: offboard, GCS and simulator loss and
the failsafe delay, each read live (as the failsafes tick), so each may change in flight."""

from __future__ import annotations

from ..params import INT32, REAL32, Applies, ParamSpec

__all__ = ["failsafe_specs"]

_LIVE = Applies.LIVE


def failsafe_specs() -> list[ParamSpec]:
    """COM_OF_LOSS_T, COM_OBL_ACT, COM_DL_LOSS_T, NAV_DLL_ACT, COM_FAIL_ACT_T, COM_SIM_LOSS_T."""
    return [
        ParamSpec(
            "COM_OF_LOSS_T",
            REAL32,
            0.5,
            0.1,
            60.0,
            "s",
            "offboard setpoint loss timeout (wall time): 0.5 s is the 2 Hz floor",
            applies=_LIVE,
        ),
        ParamSpec(
            "COM_OBL_ACT",
            INT32,
            0,
            0,
            1,
            "",
            "offboard loss action: 0 hold, 1 hold then land after COM_FAIL_ACT_T",
            applies=_LIVE,
        ),
        ParamSpec(
            "COM_DL_LOSS_T",
            REAL32,
            10.0,
            1.0,
            300.0,
            "s",
            "GCS link loss timeout (wall time)",
            applies=_LIVE,
        ),
        ParamSpec(
            "NAV_DLL_ACT",
            INT32,
            0,
            0,
            3,
            "",
            "GCS link loss action (PX4's): 0 none, 1 hold, 2 return (RTL), 3 hold then land",
            applies=_LIVE,
        ),
        ParamSpec(
            "COM_FAIL_ACT_T",
            REAL32,
            5.0,
            0.0,
            25.0,
            "s",
            "failsafe landing delay (wall time): hold this long, then land (as PX4)",
            applies=_LIVE,
        ),
        ParamSpec(
            "COM_SIM_LOSS_T",
            REAL32,
            2.0,  # a closed connection is seen at once; this is for a stalled simulator
            0.1,
            5.0,
            "s",
            "simulator silence timeout (wall time); then failsafe: disarm and wait",
            applies=_LIVE,
        ),
    ]
