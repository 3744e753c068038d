"""sonarsim.acoustics."""
