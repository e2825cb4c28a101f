"""Flights: the scenarios, flown in one process or through the MAVLink processes, scored."""
