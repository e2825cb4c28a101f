"""The project's MAVLink 2 dialect (common.xml + OCTO_* messages), imported by FC and GCS alike.

`mavlink` is the one generated module; MAVLINK20 is set first so that pymavlink's own
helpers, if a caller also uses them, speak MAVLink 2 only.
"""

import os

os.environ["MAVLINK20"] = "1"

from . import octo as mavlink

__all__ = ["mavlink"]
