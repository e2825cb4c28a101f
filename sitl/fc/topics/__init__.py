"""Topics: the frozen records and small types the FC's packages exchange (as PX4's uORB)."""
