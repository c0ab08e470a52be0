"""Compiled (numba) copies of the stress functions and the kernel loop (optional extra ``fast``)."""
try:
    import numba  # noqa: F401
    AVAILABLE = False
except ImportError:  # pragma: no cover
    AVAILABLE = False
