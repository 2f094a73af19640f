"""taig_core (placeholder)."""
