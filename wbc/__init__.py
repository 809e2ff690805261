"""quadwbc wbc package."""
