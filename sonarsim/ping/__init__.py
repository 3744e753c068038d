"""sonarsim.ping."""
