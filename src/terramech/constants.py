"""Physical constants used throughout (SI)."""

#: Standard gravity [m/s²], as in the thesis (g = 9.81).
GRAVITY = 9.81
