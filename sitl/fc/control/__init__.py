"""Control: the FlightCore the parameters describe, its parameters and the allocator registry."""
