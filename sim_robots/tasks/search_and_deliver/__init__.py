"""The search-and-deliver-message task taught by dialogue (thesis §5.2)."""
