"""Load distributions along the train (uniform, axles, phased) and the ``LOADS`` registry of
the load models a study names.  Imports only :mod:`longtrack.core`."""
