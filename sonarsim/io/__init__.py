"""sonarsim.io."""
