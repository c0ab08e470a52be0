"""The thesis's figures, each a function that computes and draws one figure."""
