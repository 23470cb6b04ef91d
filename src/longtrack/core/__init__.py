"""The lowest layer: the model and its derived quantities, vectorised cases, the case
parameters, the one result type and table of statuses, maxima, the code's resistance law,
foundation models and the paper's stated values.  Imports nothing else of longtrack."""
