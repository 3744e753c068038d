"""sonarsim.products."""
