"""Benchmarks: allocator time and quality, lockstep real-time factor, recorder throughput."""
