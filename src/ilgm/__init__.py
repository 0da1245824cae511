"""ILGM: the Infant Learning to Grasp Model (Oztop, Bradley & Arbib, Exp Brain Res 2004)."""

from ilgm._numba_cache import configure as _configure_numba_cache

_configure_numba_cache()
