"""quadwbc sim package."""
