"""Starting and watching the physics and FC child processes, and their CPU accounting."""
