"""sonarsim.coverage."""
