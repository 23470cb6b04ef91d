"""The cluster path on a real SLURM: a small study through profiles/slurm and the real
snakemake-executor-plugin-slurm gives the same table as the local run.  `.ci/run` installs
Debian's slurm-wlm and munge and brings a single-node cluster up with `.ci/slurm-up`."""

import shutil
import subprocess
import sys

import numpy as np
import pandas as pd
import yaml
from real_parts import needs
from test_workflow import ROOT, copy_workflow

SNAKEMAKE = [sys.executable, "-m", "snakemake"]
TINY = {"speed_kmh": [60, 120], "k_kN_m2": [6000], "c_Ns_m2": [9033, 75000],
        "Ls_m": [0.5, 0.9], "mass": ["rails_only", "rails_and_sleepers"], "chunk_size": 8}


def _cluster_up() -> bool:
    if shutil.which("sinfo") is None:
        return False
    return subprocess.run(["sinfo", "--noheader"], capture_output=True).returncode == 0


@needs(_cluster_up(), "a SLURM cluster answering sinfo (Debian's slurm-wlm and munge, "
                     "brought up by .ci/slurm-up)")
def test_a_study_on_a_real_slurm_cluster_equals_the_local_run(tmp_path):
    """Through profiles/slurm on the cluster, the study's table is the one its chunks give
    solved and merged here by the library (as the local rules do), bit for bit."""
    from longtrack.studies.kinds import prepare_config
    from longtrack.studies.settings import chunk_count, study_settings
    from longtrack.studies.tables import config_fingerprint, merge_study, write_chunk
    from longtrack.workflow import study_params

    copy_workflow(tmp_path)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"] = {"tiny": TINY}
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    target = "results/tiny/summary.parquet"
    # accounting is off on this cluster: job states come from squeue
    command = [*SNAKEMAKE, "--profile", "profiles/slurm", "--default-resources",
               "slurm_partition=debug", "--slurm-no-account",
               "--slurm-status-command", "squeue",
               "--slurm-init-seconds-before-status-checks", "1",
               "--seconds-between-status-checks", "2", "--latency-wait", "5", target]
    process = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True,
                             timeout=600)
    output = process.stdout + process.stderr
    assert process.returncode == 0, output[-3000:]
    assert "has been submitted with SLURM jobid" in output
    slurm = pd.read_parquet(tmp_path / target)

    prepare_config(config, ROOT / "config" / "schema.yaml")
    settings = study_settings(config, "tiny")
    fingerprint = config_fingerprint(study_params(config, "tiny"))
    chunks = [tmp_path / "here" / f"{index}.parquet" for index in range(chunk_count(settings))]
    for index, path in enumerate(chunks):
        write_chunk(settings, index, "tiny", fingerprint, path)
    merge_study(settings, "tiny", fingerprint, chunks, tmp_path / "here" / "summary.parquet")
    local = pd.read_parquet(tmp_path / "here" / "summary.parquet")
    assert len(chunks) == 2 and len(local) == 16 and (local["status"] == "ok").all()
    pd.testing.assert_frame_equal(local, slurm, check_exact=True)
    assert np.array_equal(local["case_id"], slurm["case_id"])
