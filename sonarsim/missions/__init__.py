"""sonarsim.missions."""
