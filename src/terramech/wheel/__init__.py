"""The semi-analytical wheel and tyre model (thesis ch. 6)."""
