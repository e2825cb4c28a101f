"""Benchmarks: allocator time and quality, physics cores per frame, lockstep real-time factor,
recorder throughput."""
