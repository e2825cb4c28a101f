"""Estimation: the FC's own estimator on the simulator link's sensors, and its parameters."""
