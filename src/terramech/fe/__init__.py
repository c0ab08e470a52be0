"""Finite-element workflows (thesis ch. 3–5).  Engines are optional extras: ``pip install terramech[fe]``."""
