"""Studies: the config and its checks, a study's settings, cases, chunks and Parquet tables,
the report's roles, and the experiments (the tables beyond the parameter studies that the
report reads).  Imports the layers below and :mod:`longtrack.api`."""
