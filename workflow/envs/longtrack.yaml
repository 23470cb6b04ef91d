# The software of every rule, for runs with --software-deployment-method conda (e.g. on a
# cluster without the project's .venv).  Locally `make` builds .venv from the same pins.
# pip resolves the paths below relative to this file.
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -c ../../constraints.txt
      - -e ../..[pipeline]
