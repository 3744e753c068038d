"""Numba kernels of dyncov: arrays and scalars in, ``out`` arrays written. No validation here."""
