"""The project's MAVLink 2 dialect (common.xml + OCTO_* messages), imported by FC and GCS alike.

`mavlink` is the one generated module; MAVLINK20 is set first so that pymavlink's own
helpers, if a caller also uses them, speak MAVLink 2 only.
"""

import os

os.environ["MAVLINK20"] = "1"

from . import octo as mavlink

__all__ = ["EVERY_STEP_US", "STEP_STREAMS", "mavlink"]

STEP_STREAMS = (mavlink.MAVLINK_MSG_ID_OCTO_CONTROL_STEP, mavlink.MAVLINK_MSG_ID_OCTO_GROUND_TRUTH)
"""The streams sent at control steps, in the order the FC sends them; off on every link until
that link asks (SET_MESSAGE_INTERVAL), as they would read as packet loss to other tools."""
EVERY_STEP_US = 1
"""SET_MESSAGE_INTERVAL interval for a step stream at every control step (any interval up to
the control period means every step; the FC sends one at most once a step)."""
