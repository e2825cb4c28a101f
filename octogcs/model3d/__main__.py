"""`python -m octogcs.model3d VEHICLE.toml [-o FILE]`: write the octocopter URDF for that vehicle.

Without -o it rewrites the shipped `octocopter.urdf` (commit the result).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from .urdf import FrameGeometry, octocopter_urdf

_SHIPPED = Path(__file__).with_name("octocopter.urdf")


def main() -> None:
    """Generate the URDF from the vehicle file's `[geometry]`."""
    parser = argparse.ArgumentParser(prog="python -m octogcs.model3d", description=__doc__)
    parser.add_argument("vehicle", type=Path, metavar="VEHICLE.toml")
    parser.add_argument("-o", "--output", type=Path, default=_SHIPPED, metavar="FILE.urdf")
    args = parser.parse_args()
    args.output.write_text(octocopter_urdf(FrameGeometry.from_vehicle_file(args.vehicle)))
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
