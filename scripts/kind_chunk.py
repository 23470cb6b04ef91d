"""One chunk of a study of a kind made by chunk, its rows start … stop − 1 (thin:
longtrack.studies.kinds, longtrack.studies.tables)."""

import json
import logging
import time

from longtrack.studies.kinds import STUDY_KINDS, kind_chunk_identities
from longtrack.studies.tables import config_fingerprint, write_kind_chunk

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
params = snakemake.params  # noqa: F821
kind = STUDY_KINDS[params.kind]
settings = kind.settings(json.loads(params.config), params.study)
identity = kind_chunk_identities(params.kind, params.study, config_fingerprint(params.config),
                                 settings)[params.chunk]
start, stop = identity["start"], identity["stop"]
started = time.perf_counter()
table = kind.table(settings, start, stop)
seconds = time.perf_counter() - started
write_kind_chunk(table, snakemake.output.chunk, kind.units(settings), identity,  # noqa: F821
                 seconds)
logging.info("%s.%s chunk %d: rows %d … %d in %.1f s", params.kind, params.study, params.chunk,
             start, stop - 1, seconds)
