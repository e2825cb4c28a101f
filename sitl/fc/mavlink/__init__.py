"""MAVLink: the ground-station side of the FC (receive and dispatch, parameters, commands,
missions, FTP, telemetry and its streams, links and their intervals)."""
