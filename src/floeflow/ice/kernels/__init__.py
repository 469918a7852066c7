"""Compiled (numba) kernels of the floe-field generators: plain arrays in, plain arrays out.

x_mode selects how the x edges act, in every kernel:
0 = walls on the floe extent (x_lo + r <= x <= x_hi - r), 1 = periodic with period x_hi - x_lo,
2 = bounds on the centre only (x_lo <= x < x_hi; used by ice-route chunks).
The y edges are always walls on the floe extent.
"""
