"""quadwbc trajopt package."""
