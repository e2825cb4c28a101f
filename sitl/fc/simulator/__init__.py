"""Simulator: the HIL link to `octo physics` (frames in, the actuator reply out) and its truth."""
