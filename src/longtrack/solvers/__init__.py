"""The solvers (closed form, spectral, the paper's series, the bilinear track's steady state,
time domain and the nonlinear solver) on their common base.  Imports core and loads; the
``SOLVERS`` table is :data:`longtrack.api.SOLVERS`."""
