//! Sweeps as Slurm job arrays on a real one-node cluster that the test brings up
//! (tests/common/slurm.rs): skipped, saying how to run it, where Slurm or root is missing.

use std::time::Duration;

mod common;
use common::slurm::Cluster;

/// The cluster itself: an array job and a job that waits on it both run to the end.
#[test]
fn a_private_cluster_runs_an_array_and_its_dependent_job() {
    let Some(cluster) =
        Cluster::start_or_skip("a_private_cluster_runs_an_array_and_its_dependent_job")
    else {
        return;
    };
    let out = cluster.dir.join("hello");
    let o = cluster.run(
        "sbatch",
        &[
            "--parsable",
            "--array=1-3",
            &format!("--output={}-%a.txt", out.display()),
            "--wrap",
            "echo task $SLURM_ARRAY_TASK_ID",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let array = String::from_utf8(o.stdout).unwrap().trim().to_string();
    let o = cluster.run(
        "sbatch",
        &[
            "--parsable",
            &format!("--dependency=afterok:{array}"),
            &format!("--output={}-after.txt", out.display()),
            "--wrap",
            "echo after",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let after = String::from_utf8(o.stdout).unwrap().trim().to_string();
    assert_eq!(
        cluster.wait_for(&after, Duration::from_secs(120)),
        "COMPLETED"
    );
    assert_eq!(
        cluster.job_states(&array),
        "COMPLETED\nCOMPLETED\nCOMPLETED"
    );
    for i in 1..=3 {
        let text = std::fs::read_to_string(format!("{}-{i}.txt", out.display())).unwrap();
        assert_eq!(text, format!("task {i}\n"));
    }
}
