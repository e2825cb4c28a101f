"""Navigator: where each mode flies to (setpoints, RTL, missions, offboard, sticks, profiles)."""
