"""The table of one study of a kind, made in one job or merged from its chunks' (thin:
longtrack.studies.kinds, longtrack.studies.tables)."""

import json
import logging
import time

from longtrack.studies.kinds import STUDY_KINDS, kind_chunk_identities
from longtrack.studies.tables import config_fingerprint, merge_kind_chunks, write_parquet

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(message)s")
params, chunks = snakemake.params, list(snakemake.input.chunks)  # noqa: F821
kind = STUDY_KINDS[params.kind]
settings = kind.settings(json.loads(params.config), params.study)
fingerprint = config_fingerprint(params.config)
if chunks:
    merged = merge_kind_chunks(kind_chunk_identities(params.kind, params.study, fingerprint,
                                                     settings),
                               chunks, kind.units(settings), snakemake.output.table)  # noqa: F821
    logging.info("%s.%s: %d chunks merged, %d rows", params.kind, params.study,
                 merged["chunks"], merged["rows"])
else:
    started = time.perf_counter()
    table = kind.table(settings)
    seconds = time.perf_counter() - started
    write_parquet(table, snakemake.output.table, kind.units(settings),  # noqa: F821
                  {"config_sha256": fingerprint, "solve_seconds": seconds})
    logging.info("%s.%s: %d rows (%s) in %.1f s", params.kind, params.study, len(table),
                 ", ".join(f"{status}: {count}" for status, count
                           in table["status"].value_counts().items()), seconds)
