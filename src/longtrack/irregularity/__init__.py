"""Random vertical track irregularity: spectra and bands, and the RMS response through the
phased transfer function.  Imports core and loads."""
