"""What runs on the flight-control board: vehicle model, effectiveness, controllers, allocators.

Pure computation on numpy: no I/O, no threads, no sockets.
"""

from .allocators import (
    ALLOCATORS,
    Allocation,
    AllocationFlags,
    AllocationInput,
    Allocator,
    make_allocator,
)
from .controller import NominalController, WrenchCommand
from .effectiveness import (
    ROTOR_COUNT,
    UNIT_COUNT,
    Effectiveness,
    peak_unit_thrust_n,
    unit_thrust_and_tilt,
)
from .errors import FirmwareModelError
from .estimator import Estimator, EstimatorParams, EstimatorStatus
from .flight_core import CoreStage, FlightCore, FlightOutput, StageLap
from .options import ControlOptions, MixerPolicy
from .profile import AXES, ProfilePhase, TrapezoidProfile
from .state import Setpoint, VehicleEstimate
from .unit_controller import MotorCommands, UnitControllers
from .unit_out import least_peak_unit_thrust_n
from .vehicle import KGF_N, Vehicle, VehicleFileError, default_vehicle_path, parse_vehicle

__all__ = [
    "ALLOCATORS",
    "AXES",
    "KGF_N",
    "ROTOR_COUNT",
    "UNIT_COUNT",
    "Allocation",
    "AllocationFlags",
    "AllocationInput",
    "Allocator",
    "ControlOptions",
    "CoreStage",
    "Effectiveness",
    "Estimator",
    "EstimatorParams",
    "EstimatorStatus",
    "FirmwareModelError",
    "FlightCore",
    "FlightOutput",
    "MixerPolicy",
    "MotorCommands",
    "NominalController",
    "ProfilePhase",
    "Setpoint",
    "StageLap",
    "TrapezoidProfile",
    "UnitControllers",
    "Vehicle",
    "VehicleEstimate",
    "VehicleFileError",
    "WrenchCommand",
    "default_vehicle_path",
    "least_peak_unit_thrust_n",
    "make_allocator",
    "parse_vehicle",
    "peak_unit_thrust_n",
    "unit_thrust_and_tilt",
]
