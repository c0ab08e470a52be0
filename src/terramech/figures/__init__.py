"""The thesis's figures, each a function that computes and draws one figure."""

from .chapter6 import FIGURES, FigureData, draw, generate, write

__all__ = ["FIGURES", "FigureData", "draw", "generate", "write"]
