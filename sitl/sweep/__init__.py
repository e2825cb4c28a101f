"""Campaigns: Monte Carlo sweeps of deterministic flights on one concurrent.futures.Executor
(a process pool, or a Dask cluster's), results appended per task, resumable, reported."""
