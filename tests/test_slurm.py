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
    tables = {}
    for where in ("local", "slurm"):
        directory = tmp_path / where
        directory.mkdir()
        copy_workflow(directory)
        config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
        config["studies"] = {"tiny": TINY}
        (directory / "config" / "config.yaml").write_text(yaml.safe_dump(config))
        target = "results/tiny/summary.parquet"
        if where == "local":
            command = [*SNAKEMAKE, "--cores", "2", target]
        else:  # accounting is off on this cluster: job states come from squeue
            command = [*SNAKEMAKE, "--profile", "profiles/slurm", "--default-resources",
                       "slurm_partition=debug", "--slurm-no-account",
                       "--slurm-status-command", "squeue",
                       "--slurm-init-seconds-before-status-checks", "1",
                       "--seconds-between-status-checks", "2", "--latency-wait", "5", target]
        process = subprocess.run(command, cwd=directory, capture_output=True, text=True,
                                 timeout=600)
        output = process.stdout + process.stderr
        assert process.returncode == 0, output[-3000:]
        if where == "slurm":
            assert "has been submitted with SLURM jobid" in output
        tables[where] = pd.read_parquet(directory / target)
    local, slurm = tables["local"], tables["slurm"]
    assert len(local) == 16 and (local["status"] == "ok").all()
    pd.testing.assert_frame_equal(local, slurm, check_exact=True)
    assert np.array_equal(local["case_id"], slurm["case_id"])
