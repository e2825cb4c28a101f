"""The MN allocator's offline side: dataset generation and Levenberg–Marquardt training."""
