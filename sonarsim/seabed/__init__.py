"""sonarsim.seabed."""
