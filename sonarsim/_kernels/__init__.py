"""Numba kernels of sonarsim: arrays and scalars in, ``out`` arrays written. No validation here."""
